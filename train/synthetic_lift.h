// train/synthetic_lift.h — a generated 2D -> 3D lifting task: random poses of a 17-joint
// Human3.6M-style skeleton seen by random pinhole cameras. It needs no data files, so the
// quick-start demo and the tests can train the Martinez network anywhere.
//
// Each sample: a skeleton scaled to a random height (1.5-1.95 m), random joint angles inside
// human ranges, a random heading, a camera 3-6 m away at 0.8-1.8 m height looking at the
// pelvis (f = 1000 px, principal point (500, 500)).
//   x (34 x N): 2D keypoints in pixels relative to the projected pelvis, joint-major (u, v)
//   y (51 x N): 3D keypoints in metres in the camera frame relative to the pelvis, (x, y, z)
// Joint order is h36m17 (Hip, RHip, RKnee, RFoot, LHip, LKnee, LFoot, Spine, Thorax, Neck,
// Head, LShoulder, LElbow, LWrist, RShoulder, RElbow, RWrist). Deterministic from the seed.
#pragma once

#include <cstdint>

#include "nn/tensor.h"

namespace stickbot::train {

struct LiftSamples {
  nn::Mat<float> x, y;
};

LiftSamples synthetic_lift(nn::Index n, uint64_t seed);

// Per-row z-scoring from a training set: (v - mean) / std, std floored at 1e-6.
struct ZScore {
  nn::Vec<float> mean, std;
  static ZScore fit(const nn::Mat<float>& m);
  void apply(nn::Mat<float>& m) const;
  void invert(nn::Mat<float>& m) const;
};

}  // namespace stickbot::train

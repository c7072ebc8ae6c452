// data/sequence.h — one recording turned into training data: the pipeline shared by
// `stickbot data build` and by generators that make motion themselves (issue 8).
//
// Contract
//   make_sequence(clip | markers, options, meta) runs, at the source rate: forward kinematics,
//   keypoints of options.set through options.map, labels (twist, flexion, arm total twist,
//   segment rotations) with discontinuity repair and masks (skeletal sources only), gap filling
//   and optional Savitzky-Golay smoothing of the keypoints; then resamples everything to
//   options.fps (0 keeps the source rate), derives root-relative and STONES-normalised keypoints,
//   places cameras (virtual, or options.real_cameras) and projects the keypoints to 2D with
//   optional noise/dropout. Arrays are float32, row-major, metres and radians:
//     keypoints3d / keypoints3d_root / keypoints3d_norm: T x K x 3; keypoint_flags: T x K
//     twist, twist_mask: T x 8; flexion: T x 4; arm_total_twist: T x 2
//     segment_rotation: T x 8 x 3 x 3; segment_rot6d: T x 8 x 6
//     per camera: keypoints2d T x K x 2 (pixels, NaN = not visible), keypoints3d_cam T x K x 3
//   Marker sources have no twist labels (has_labels false). A generator that has keypoints but no
//   skeleton packs them into a MarkerTable labelled with the set's names and uses map "none".
//   Deterministic: virtual cameras and noise are seeded by options.seed and meta.name.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "data/camera.h"
#include "data/discontinuity.h"
#include "data/gap_fill.h"
#include "data/keypoint_set.h"
#include "data/labels.h"
#include "data/markers.h"
#include "data/skeleton.h"

namespace stickbot::data {

struct SequenceOptions {
  KeypointSet set;
  SkeletonMap map;
  double fps = 0;                 // target frame rate; 0 keeps the source rate
  int max_gap = 12;               // frames (source rate) filled by cubic interpolation
  int savgol_window = 0, savgol_order = 2;  // window 0 = no smoothing
  TwistMethod twist = TwistMethod::SwingTwist;
  DiscontinuityOptions jumps;
  VirtualCameraOptions virtual_cameras;
  std::vector<Camera> real_cameras;  // when not empty, used instead of virtual ones
  double camera_metres_per_unit = 1; // unit of real_cameras' T relative to metres
  double noise_px = 0, dropout = 0;
  bool scale_normalise = false;
  bool store_motion = true;       // keep the resampled skeleton motion (for BVH export)
  uint64_t seed = 0;
};

struct SequenceMeta {
  std::string name, subject, action, source, format;
  std::string up_axis = "y";
};

struct SequenceCamera {
  Camera camera;
  std::vector<float> keypoints2d;      // T x K x 2
  std::vector<float> keypoints3d_cam;  // T x K x 3
};

struct Sequence {
  SequenceMeta meta;
  double fps = 0, source_fps = 0;
  int frames = 0, source_frames = 0;
  std::vector<std::string> keypoint_names;
  std::string keypoint_set, map, twist_method;
  std::vector<float> keypoints3d, keypoints3d_root, keypoints3d_norm;
  std::vector<uint8_t> keypoint_flags;
  bool has_labels = false;
  std::vector<float> twist, flexion, arm_total_twist, segment_rotation, segment_rot6d;
  std::vector<uint8_t> twist_mask;
  std::vector<SequenceCamera> cameras;
  JumpReport jumps;
  GapReport gaps;
  double norm_scale = 1;
  bool has_motion = false;
  Skeleton skeleton;
  Motion motion;
  std::vector<std::string> warnings;
  int K() const { return int(keypoint_names.size()); }
};

Sequence make_sequence(const SkeletalClip& clip, const SequenceOptions& options, const SequenceMeta& meta);
Sequence make_sequence(const MarkerTable& markers, const SequenceOptions& options, const SequenceMeta& meta);

// Motion resampled by slerp (rotations) and linear interpolation (translations).
Motion resample_motion(const Motion& m, double fps_out);

}  // namespace stickbot::data

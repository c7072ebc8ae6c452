// infer/runtime/lift_stage.h — 2D keypoints (pixels) -> 3D world keypoints with a lifting model
// (train/model_runtime.h, task lift: Martinez et al. 2017, lift_gru), then the camera placement
// (infer/runtime/camera_placement.h).
//
// The model's keypoint set must be the stream's (same names in the same order): the
// constructor throws std::invalid_argument naming both otherwise, or when the model is not a
// lift model. run() takes all K points (the caller holds missing ones at their last value) and
// gives K world points; it returns false when the network produced a non-finite value. A
// test_flip model runs the frame and its mirror as two streams of one forward and averages
// them (train/model_runtime.h). No allocation after construction.
#pragma once

#include <string>
#include <vector>

#include "data/keypoint_set.h"
#include "infer/runtime/camera_placement.h"
#include "infer/runtime/frame_network.h"
#include "train/model_runtime.h"

namespace stickbot::infer {

class LiftStage {
 public:
  LiftStage(const std::string& model_path, const data::KeypointSet& stream_set, const CameraPlacement& camera,
            FrameNetworkOptions network);
  bool run(const double* pixels, double* world);
  void reset();
  void prefetch() const { net_->prefetch(); }
  const train::ModelRuntime& model() const { return model_; }

 private:
  train::ModelRuntime model_;
  std::unique_ptr<FrameNetwork> net_;
  Eigen::Matrix3d to_world_;
  std::vector<float> frame_, prev_, features_, decoded_;
  std::vector<float> mframe_, mprev_, mdecoded_, unmirrored_;  // test_flip: the mirrored stream
  bool have_prev_ = false;
};

// Throws unless `model`'s keypoint set has the names of `set` in the same order.
void require_same_keypoints(const train::ModelRuntime& model, const data::KeypointSet& set, const std::string& path);

}  // namespace stickbot::infer

// infer/runtime/rot_stage.h — limb twists from a rotation model (train/model_runtime.h: task
// rot, STONES, on world 3D keypoints; or rot2d on the stream's 2D pixels).
//
// The model's keypoint set is found in the pipeline's by landmark (its keypoints may be a
// subset, in any order); the constructor throws std::invalid_argument naming a landmark the
// pipeline lacks. run() takes the pipeline's points (K x 3 world, z up, for rot; K x 2 pixels
// for rot2d; all finite) and writes the 8 twists in the label limb order of
// data/keypoint_set.h (named l_upperarm, r_upperarm, l_forearm, ... for the maps), radians; false when the model gave a non-finite value. No
// allocation after construction (prepare_rot_input sizes its buffers on the first call).
#pragma once

#include <string>
#include <vector>

#include "data/keypoint_set.h"
#include "infer/runtime/frame_network.h"
#include "train/model_runtime.h"

namespace stickbot::infer {

class RotStage {
 public:
  RotStage(const std::string& model_path, const data::KeypointSet& pipeline_set, FrameNetworkOptions network);
  bool run(const double* points, double* twists);
  void reset();
  void prefetch() const { net_->prefetch(); }
  train::Task task() const { return model_.task(); }
  int input_dims() const { return model_.task() == train::Task::Rot ? 3 : 2; }
  const std::vector<std::string>& twist_names() const { return twist_names_; }  // l_upperarm, ...

 private:
  train::ModelRuntime model_;
  std::unique_ptr<FrameNetwork> net_;
  std::vector<int> column_;  // pipeline keypoint of each model keypoint
  std::vector<float> points_, frame_, prev_, features_;
  float decoded_[8] = {};
  std::vector<std::string> twist_names_;
  bool have_prev_ = false;
};

}  // namespace stickbot::infer

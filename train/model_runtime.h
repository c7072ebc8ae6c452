// train/model_runtime.h — a trained model (stickbot train's model.h5) ready for live frames:
// the real-time runtime (infer/) and anything else that feeds frames one at a time.
//
// Contract
//   load(path) reads the network, the task, keypoint set, window, input options and the
//   z-score statistics. Per frame the caller gives the frame's positions in the units and
//   preparation the training data used:
//     rot          keypoints in the STONES-normalised frame (data/normalise.h), metres, K x 3
//                  (prepare_rot_input does the normalisation from world keypoints)
//     rot2d, lift  2D keypoints in pixels, K x 2 (root-relative subtraction, when the model was
//                  trained with it, happens here)
//   input(frame, prev, out): the network input of one frame (features_per_frame values): the
//   positions, plus their change from `prev` when the model uses velocities and the limb-frame
//   features (train/limb_features.h) when it uses them, z-scored.
//   decode(raw, out): de-normalises a network output; rot tasks give 8 twist angles (radians,
//   limb order of data/keypoint_set.h), lift gives K x 3 root-relative camera-frame metres
//   with the root joint (0, 0, 0) put back. Neither allocates.
//   test_flip() (lift, config "test_flip"): the caller also runs the mirrored frame
//   (mirror_pixels: left <-> right about the training cameras' principal point x) and averages
//   mirror_decoded() of that output with the plain one. A model with a look-ahead ("lag")
//   does not load: it answers late.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "data/keypoint_set.h"
#include "nn/network.h"
#include "train/config.h"
#include "train/limb_features.h"
#include "train/samples.h"

namespace stickbot::train {

// The metadata load() and `stickbot eval` read, written by `stickbot train` and by the bench's
// untrained models alike (docs/formats-model.md); writers add their own keys (history, split).
// mirror_cx: the training cameras' mean principal point x in pixels (test_flip models need it).
nlohmann::json model_metadata(const RunConfig& cfg, const std::string& keypoint_set,
                              const std::vector<std::string>& keypoint_names, int root, double mirror_cx,
                              long features_per_frame, long outputs);

class ModelRuntime {
 public:
  static ModelRuntime load(const std::string& path);

  Task task() const { return task_; }
  int window() const { return window_; }
  int keypoints() const { return int(set_.keypoints.size()); }
  int dim() const { return dim_; }                       // position values per frame (K*3 or K*2)
  int features_per_frame() const { return int(train::features_per_frame(dim_, velocities_, limb_frames_)); }
  int outputs() const { return task_ == Task::Lift ? 3 * keypoints() : 8; }  // decoded values
  const data::KeypointSet& keypoint_set() const { return set_; }
  nn::Network<float>& network() { return *net_; }

  void input(const float* frame, const float* prev, float* out) const;
  void decode(const float* raw, float* out) const;
  bool test_flip() const { return test_flip_; }
  void mirror_pixels(const float* in, float* out) const;  // K x 2 -> K x 2
  void mirror_decoded(const float* in, float* out) const;  // K x 3 -> K x 3 (camera frame)

  // World keypoints (K x 3, metres, `up` = vertical axis 0/1/2) -> the STONES-normalised frame
  // the rot models take. Frames with a missing pelvis or hip give NaN.
  void prepare_rot_input(const float* world, int up, float* out) const;

 private:
  Task task_ = Task::Rot;
  int window_ = 1, dim_ = 0, root_ = -1, raw_outputs_ = 0;
  bool sincos_ = false, velocities_ = false, root_relative_2d_ = false, limb_frames_ = false, test_flip_ = false;
  float mirror_cx_ = 0;
  LimbFeatureIndex limb_index_;
  data::KeypointSet set_;
  Normaliser norm_;
  std::unique_ptr<nn::Network<float>> net_;
};

}  // namespace stickbot::train

#include "infer/runtime/rot_stage.h"

#include <cmath>
#include <stdexcept>


namespace stickbot::infer {

namespace {

// A label limb of data/keypoint_set.h ("upperarm_l") -> the twist name the retargeting maps use
// ("l_upperarm"; infer/retarget/human_motion.h, twist_names).
std::string twist_name(const std::string& label) {
  const size_t u = label.rfind('_');
  if (u == std::string::npos || u + 2 != label.size()) return label;
  return label.substr(u + 1) + "_" + label.substr(0, u);
}

}  // namespace

RotStage::RotStage(const std::string& path, const data::KeypointSet& set, FrameNetworkOptions network)
    : model_(train::ModelRuntime::load(path)) {
  if (model_.task() == train::Task::Lift)
    throw std::invalid_argument(path + ": --rot-model needs a rotation model (task rot or rot2d), this one lifts");
  const data::KeypointSet& ms = model_.keypoint_set();
  for (const data::Keypoint& k : ms.keypoints) {
    int found = -1;
    for (int i = 0; i < set.size(); ++i)
      if (set.keypoints[size_t(i)].landmark == k.landmark) found = i;
    if (found < 0)
      throw std::invalid_argument(path + ": the rotation model needs landmark '" + k.landmark + "' (keypoint '" + k.name +
                                  "' of set '" + ms.name + "'), which keypoint set '" + set.name + "' does not have");
    column_.push_back(found);
  }
  for (int l = 0; l < data::kLimbs; ++l) twist_names_.push_back(twist_name(data::kLimbNames[size_t(l)]));
  net_ = std::make_unique<FrameNetwork>(model_.network(), model_.window(), network);
  const int K = model_.keypoints(), d = input_dims();
  points_.assign(size_t(K) * 3, 0.f);
  frame_.assign(size_t(K) * d, 0.f);
  prev_.assign(size_t(K) * d, 0.f);
  features_.assign(size_t(model_.features_per_frame()), 0.f);
  if (net_->inputs() != model_.features_per_frame())
    throw std::invalid_argument(path + ": the network takes " + std::to_string(net_->inputs()) + " inputs, its statistics " +
                                std::to_string(model_.features_per_frame()));
  // prepare_rot_input keeps per-thread buffers: size them now, not on the first live frame
  if (model_.task() == train::Task::Rot) model_.prepare_rot_input(points_.data(), 2, frame_.data());
}

void RotStage::reset() {
  net_->reset();
  have_prev_ = false;
}

bool RotStage::run(const double* points, double* twists) {
  const int K = model_.keypoints(), d = input_dims();
  if (model_.task() == train::Task::Rot) {
    for (int k = 0; k < K; ++k)
      for (int c = 0; c < 3; ++c) points_[size_t(k) * 3 + c] = float(points[size_t(column_[size_t(k)]) * 3 + c]);
    model_.prepare_rot_input(points_.data(), 2, frame_.data());  // our world is z up
  } else {
    for (int k = 0; k < K; ++k)
      for (int c = 0; c < 2; ++c) frame_[size_t(k) * 2 + c] = float(points[size_t(column_[size_t(k)]) * 2 + c]);
  }
  (void)d;
  model_.input(frame_.data(), have_prev_ ? prev_.data() : nullptr, features_.data());
  prev_ = frame_;
  have_prev_ = true;
  model_.decode(net_->step(features_.data()), decoded_);
  bool finite = true;
  for (int l = 0; l < 8; ++l) {
    twists[l] = decoded_[l];
    finite &= std::isfinite(twists[l]);
  }
  return finite;
}

}  // namespace stickbot::infer

#include "infer/runtime/lift_stage.h"

#include <cmath>
#include <stdexcept>

namespace stickbot::infer {

void require_same_keypoints(const train::ModelRuntime& model, const data::KeypointSet& set, const std::string& path) {
  if (model.keypoint_set().names() != set.names())
    throw std::invalid_argument(path + ": the model was trained on keypoint set '" + model.keypoint_set().name +
                                "', the stream declares '" + set.name + "' (--keypoints " + model.keypoint_set().name + ")");
}

LiftStage::LiftStage(const std::string& path, const data::KeypointSet& set, const CameraPlacement& camera, FrameNetworkOptions network)
    : model_(train::ModelRuntime::load(path)), to_world_(camera.camera_to_world) {
  if (model_.task() != train::Task::Lift)
    throw std::invalid_argument(path + ": --lift-model needs a lifting model (task lift), this one is task '" +
                                train::task_name(model_.task()) + "'");
  require_same_keypoints(model_, set, path);
  const int streams = model_.test_flip() ? 2 : 1;
  net_ = std::make_unique<FrameNetwork>(model_.network(), model_.window(), network, streams);
  const int K = model_.keypoints();
  frame_.assign(size_t(K) * 2, 0.f);
  prev_.assign(size_t(K) * 2, 0.f);
  mframe_ = mprev_ = frame_;
  features_.assign(size_t(model_.features_per_frame()) * size_t(streams), 0.f);
  decoded_.assign(size_t(K) * 3, 0.f);
  mdecoded_ = unmirrored_ = decoded_;
  if (net_->inputs() != model_.features_per_frame())
    throw std::invalid_argument(path + ": the network takes " + std::to_string(net_->inputs()) + " inputs, its statistics " +
                                std::to_string(model_.features_per_frame()));
}

void LiftStage::reset() {
  net_->reset();
  have_prev_ = false;
}

bool LiftStage::run(const double* pixels, double* world) {
  const int K = model_.keypoints();
  for (int i = 0; i < 2 * K; ++i) frame_[size_t(i)] = float(pixels[i]);
  model_.input(frame_.data(), have_prev_ ? prev_.data() : nullptr, features_.data());
  prev_ = frame_;  // same size: no allocation
  if (model_.test_flip()) {
    model_.mirror_pixels(frame_.data(), mframe_.data());
    model_.input(mframe_.data(), have_prev_ ? mprev_.data() : nullptr, features_.data() + model_.features_per_frame());
    mprev_ = mframe_;
  }
  have_prev_ = true;
  model_.decode(net_->step(features_.data()), decoded_.data());
  if (model_.test_flip()) {
    model_.decode(net_->output(1), mdecoded_.data());
    model_.mirror_decoded(mdecoded_.data(), unmirrored_.data());
    for (size_t i = 0; i < decoded_.size(); ++i) decoded_[i] = 0.5f * (decoded_[i] + unmirrored_[i]);
  }
  double floor = INFINITY;
  bool finite = true;
  for (int k = 0; k < K; ++k) {
    const Eigen::Vector3d c(decoded_[size_t(k) * 3], decoded_[size_t(k) * 3 + 1], decoded_[size_t(k) * 3 + 2]);
    const Eigen::Vector3d w = to_world_ * c;
    finite &= w.allFinite();
    for (int d = 0; d < 3; ++d) world[k * 3 + d] = w[d];
    floor = std::min(floor, w.z());
  }
  if (!finite || !std::isfinite(floor)) return false;
  for (int k = 0; k < K; ++k) world[k * 3 + 2] -= floor;  // lowest point on the floor
  return true;
}

}  // namespace stickbot::infer

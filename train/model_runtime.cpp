#include "train/model_runtime.h"

#include <cmath>
#include <stdexcept>

#include "data/normalise.h"
#include "nn/loss.h"
#include "nn/model_io.h"

namespace stickbot::train {

nlohmann::json model_metadata(const RunConfig& cfg, const std::string& keypoint_set,
                              const std::vector<std::string>& keypoint_names, int root, double mirror_cx,
                              long features_per_frame, long outputs) {
  return {{"task", task_name(cfg.task)}, {"window", cfg.window}, {"lag", cfg.lag}, {"mirror_cx", mirror_cx},
          {"angles", cfg.sincos ? "sincos" : "wrapped"}, {"keypoint_set", keypoint_set},
          {"keypoint_names", keypoint_names}, {"root", root}, {"config", to_json(cfg)},
          {"features_per_frame", features_per_frame}, {"outputs", outputs}};
}

ModelRuntime ModelRuntime::load(const std::string& path) {
  ModelRuntime m;
  nn::LoadedModelInfo info;
  m.net_ = nn::load_model<float>(path, &info);
  const nlohmann::json& meta = info.metadata;
  if (!meta.contains("config") || !meta.contains("keypoint_set"))
    throw std::invalid_argument(path + ": not a model trained by `stickbot train` (no task/config metadata)");
  const RunConfig cfg = parse_run_config(meta.at("config"), path + " (stored config)");
  if (cfg.lag > 0)
    throw std::invalid_argument(path + ": the model looks " + std::to_string(cfg.lag) +
                                " frames ahead (config \"lag\"), so it cannot run frame by frame; use it with "
                                "`stickbot eval`, or train a causal model (lag 0) for the real-time runtime");
  m.task_ = cfg.task;
  m.window_ = cfg.window;
  m.sincos_ = cfg.sincos;
  m.velocities_ = cfg.velocities;
  m.root_relative_2d_ = cfg.root_relative_2d;
  m.limb_frames_ = cfg.limb_frames;
  m.test_flip_ = cfg.test_flip;
  m.mirror_cx_ = meta.value("mirror_cx", 0.f);
  if (m.test_flip_ && !meta.contains("mirror_cx"))
    throw std::invalid_argument(path + ": a test_flip model needs its training cameras' \"mirror_cx\" in the metadata");
  m.set_ = data::load_keypoint_set(meta.at("keypoint_set").get<std::string>());
  m.root_ = meta.value("root", m.set_.origin);
  if (m.limb_frames_) m.limb_index_ = LimbFeatureIndex::from(m.set_);
  m.dim_ = m.keypoints() * (cfg.task == Task::Rot ? 3 : 2);
  m.norm_ = Normaliser::from_model(info, path);
  if (m.norm_.in_mean.size() != m.features_per_frame())
    throw std::invalid_argument(path + ": input statistics for " + std::to_string(m.norm_.in_mean.size()) +
                                " features, the model's keypoint set gives " + std::to_string(m.features_per_frame()));
  m.raw_outputs_ = int(m.net_->out_features());
  return m;
}

void ModelRuntime::input(const float* frame, const float* prev, float* out) const {
  const int K = keypoints();
  auto pos = [&](const float* f, int i) {
    if (task_ == Task::Rot || !root_relative_2d_ || root_ < 0) return f[i];
    return f[i] - f[2 * root_ + (i % 2)];
  };
  for (int i = 0; i < dim_; ++i) out[i] = pos(frame, i);
  if (velocities_)
    for (int i = 0; i < dim_; ++i) out[dim_ + i] = out[i] - pos(prev ? prev : frame, i);
  if (limb_frames_) limb_features(limb_index_, frame, out + (velocities_ ? 2 * dim_ : dim_));
  const int F = features_per_frame();
  for (int i = 0; i < F; ++i) {
    const float keep = norm_.in_keep.size() ? norm_.in_keep(i) : 1.f;
    out[i] = keep * (out[i] - norm_.in_mean(i)) / norm_.in_std(i);
  }
  (void)K;
}

void ModelRuntime::mirror_pixels(const float* in, float* out) const {
  for (int k = 0; k < keypoints(); ++k) {
    const int m = set_.mirror[size_t(k)];
    out[2 * k] = 2 * mirror_cx_ - in[2 * m];
    out[2 * k + 1] = in[2 * m + 1];
  }
}

void ModelRuntime::mirror_decoded(const float* in, float* out) const {
  for (int k = 0; k < keypoints(); ++k) {
    const int m = set_.mirror[size_t(k)];
    out[3 * k] = -in[3 * m];
    out[3 * k + 1] = in[3 * m + 1];
    out[3 * k + 2] = in[3 * m + 2];
  }
}

void ModelRuntime::decode(const float* raw, float* out) const {
  auto value = [&](int i) {
    return norm_.out_mean.size() ? raw[i] * norm_.out_std(i) + norm_.out_mean(i) : raw[i];
  };
  if (task_ != Task::Lift) {
    for (int l = 0; l < 8; ++l)
      out[l] = sincos_ ? std::atan2(value(2 * l), value(2 * l + 1)) : nn::wrap_angle(value(l));
    return;
  }
  int r = 0;
  for (int k = 0; k < keypoints(); ++k) {
    if (k == root_) {
      out[3 * k] = out[3 * k + 1] = out[3 * k + 2] = 0;
      continue;
    }
    for (int d = 0; d < 3; ++d) out[3 * k + d] = value(3 * r + d);
    ++r;
  }
}

void ModelRuntime::prepare_rot_input(const float* world, int up, float* out) const {
  const int K = keypoints();
  thread_local std::vector<Eigen::Vector3d> in, res;  // one frame; sized once per thread
  in.resize(size_t(K));
  for (int k = 0; k < K; ++k) in[size_t(k)] = Eigen::Vector3d(world[3 * k], world[3 * k + 1], world[3 * k + 2]);
  data::normalise_stones(in, 1, set_, up, false, res);
  for (int k = 0; k < K; ++k)
    for (int d = 0; d < 3; ++d) out[3 * k + d] = float(res[size_t(k)][d]);
}

}  // namespace stickbot::train

#include "train/predict.h"

namespace stickbot::train {

nn::Mat<float> predict(nn::Network<float>& net, const SampleSet& s, const Normaliser& norm,
                       const std::vector<int64_t>& idx_in, nn::Index batch) {
  const std::vector<int64_t>& idx = idx_in.empty() ? s.samples : idx_in;
  const int64_t N = int64_t(idx.size());
  nn::Mat<float> raw(s.out, N), x, y, w;
  for (int64_t b0 = 0; b0 < N; b0 += batch) {
    const int64_t n = std::min<int64_t>(batch, N - b0);
    make_batch(s, norm, idx.data() + b0, n, nullptr, nullptr, x, y, w);
    raw.middleCols(b0, n) = net.forward(x, nn::Mode::Infer, s.window);
  }
  norm.invert_outputs(raw);
  if (s.task == Task::Lift) return raw;
  return decode_angles(s, raw);
}

nn::Mat<float> targets(const SampleSet& s, const std::vector<int64_t>& idx) {
  const bool angles = s.task != Task::Lift;
  nn::Mat<float> t(angles ? s.twist.rows() : s.out, nn::Index(idx.size()));
  for (size_t i = 0; i < idx.size(); ++i) t.col(nn::Index(i)) = angles ? s.twist.col(idx[i]) : s.Y.col(idx[i]);
  return t;
}

nn::Mat<float> label_weights(const SampleSet& s, const std::vector<int64_t>& idx) {
  if (s.task == Task::Lift) return {};
  const int per = s.sincos ? 2 : 1;
  nn::Mat<float> w(s.twist.rows(), nn::Index(idx.size()));
  for (size_t i = 0; i < idx.size(); ++i)
    for (nn::Index l = 0; l < w.rows(); ++l) w(l, nn::Index(i)) = s.W(per * l, idx[i]);
  return w;
}

double validation_metric(const SampleSet& s, const nn::Mat<float>& pred, const std::vector<int64_t>& idx_in) {
  const std::vector<int64_t>& idx = idx_in.empty() ? s.samples : idx_in;
  if (s.task == Task::Lift) return mpjpe_mm(pred, targets(s, idx));
  return angle_metrics(pred, targets(s, idx), label_weights(s, idx)).rmse_deg_mean;
}

std::string metric_name(Task t) { return t == Task::Lift ? "mpjpe_mm" : "rmse_deg_mean"; }

nn::Mat<float> flat_features(const SampleSet& s, const Normaliser& norm, const std::vector<int64_t>& idx_in) {
  const std::vector<int64_t>& idx = idx_in.empty() ? s.samples : idx_in;
  const int64_t N = int64_t(idx.size());
  const nn::Index per = s.features_per_frame() * s.window;
  nn::Mat<float> f(per, N), x, y, w;
  const int64_t batch = 8192;
  for (int64_t b0 = 0; b0 < N; b0 += batch) {
    const int64_t n = std::min<int64_t>(batch, N - b0);
    make_batch(s, norm, idx.data() + b0, n, nullptr, nullptr, x, y, w);
    f.middleCols(b0, n) = Eigen::Map<const nn::Mat<float>>(x.data(), per, n);
  }
  return f;
}

}  // namespace stickbot::train

#include "train/predict.h"

namespace stickbot::train {

nn::Mat<float> predict(nn::Network<float>& net, const SampleSet& s, const Normaliser& norm,
                       const std::vector<int64_t>& idx_in, nn::Index batch) {
  const std::vector<int64_t>& idx = idx_in.empty() ? s.samples : idx_in;
  const int64_t N = int64_t(idx.size());
  nn::Mat<float> x, y, w;
  auto forward = [&](const Augment* aug, nn::Rng* rng) {
    nn::Mat<float> out(s.out, N);
    for (int64_t b0 = 0; b0 < N; b0 += batch) {
      const int64_t n = std::min<int64_t>(batch, N - b0);
      make_batch(s, norm, idx.data() + b0, n, aug, rng, x, y, w);
      out.middleCols(b0, n) = net.forward(x, nn::Mode::Infer, s.window);
    }
    norm.invert_outputs(out);
    return out;
  };
  nn::Mat<float> raw = forward(nullptr, nullptr);
  if (s.test_flip && s.task == Task::Lift) {  // the mirrored input's prediction, mirrored back
    Augment flip;
    flip.mirror = true;
    flip.mirror_p = 1;  // every sample: uniform() < 1 always (the rng then only draws a scale factor of 1)
    nn::Rng rng(1);
    nn::Mat<float> m = forward(&flip, &rng);
    for (int64_t i = 0; i < N; ++i) mirror_targets(s, m.col(i).data(), nullptr);
    raw = 0.5f * (raw + m);
  }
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

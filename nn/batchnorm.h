// nn/batchnorm.h — BatchNorm1d with PyTorch semantics.
//
// Train:  mu, var = mean and biased variance of each feature over the batch
//         xhat = (x - mu) / sqrt(var + eps);   y = gamma * xhat + beta
//         running = (1 - momentum) * running + momentum * batch_stat  (momentum 0.1 as PyTorch;
//         running_var takes the unbiased variance N/(N-1) * var)
// Eval:   the same with running statistics.
// Backward (Train): dx = gamma/(N sqrt(var+eps)) * (N gy - sum(gy) - xhat * sum(gy xhat)).
// Parameters "weight" (gamma) and "bias" (beta) when affine; buffers "running_mean",
// "running_var", "num_batches_tracked". Training needs a batch of N >= 2.
#pragma once

#include "nn/module.h"

namespace stickbot::nn {

template <class T>
class BatchNorm1d : public Module<T> {
 public:
  explicit BatchNorm1d(Index features, double eps = 1e-5, double momentum = 0.1, bool affine = true);

  const Mat<T>& forward(const Mat<T>& x, Mode mode) override;
  const Mat<T>& backward(const Mat<T>& gy) override;
  void collect(Collector<T>& c, const std::string& prefix) override;
  Index in_features() const override { return n_; }
  Index out_features() const override { return n_; }
  nlohmann::json config() const override;
  bool couples_batch() const override { return true; }

  // Per-feature y = scale * x + shift that equals this layer in Eval mode (for folding).
  void eval_affine(Vec<T>& scale, Vec<T>& shift) const;

 private:
  Index n_;
  double eps_, momentum_;
  bool affine_;
  Param<T> gamma_, beta_;
  Buffer<T> running_mean_, running_var_, batches_;
  Mode mode_ = Mode::Eval;
  const Mat<T>* x_ = nullptr;
  Vec<T> mean_, var_, istd_, scale_, shift_, sum_g_, sum_gx_;
  Mat<T> xhat_, y_, dx_;
};

}  // namespace stickbot::nn

// nn/linear.h — fully connected layer, PyTorch nn.Linear semantics.
//
//   y = W x + b        W: out x in, b: out, x: in x N, y: out x N
//   dW = gy x^T,  db = sum_n gy,  dx = W^T gy
// Parameters "weight" (out x in, PyTorch layout in files) and "bias" (optional).
// Default initialiser: PyTorch's (U(+-1/sqrt(in)) for both); configurable.
//
// max_norm c > 0 (Martinez et al. 2017, as their code does with tf.clip_by_norm in the graph):
// the layer uses W_eff = s W with s = min(1, c / ||W||_F), and gradients flow through the clip:
//   y = s W x + b,  dx = s W^T gy,  dW = s G - (c <G, W> / ||W||^3) W  when clipped (G = gy x^T).
// (nn/regularize.h's apply_max_norm is the other convention: projecting W after each step.)
#pragma once

#include "nn/activation.h"
#include "nn/batchnorm.h"
#include "nn/module.h"

namespace stickbot::nn {

template <class T>
class Linear : public Module<T> {
 public:
  Linear(Index in, Index out, bool bias = true, Init weight_init = Init::TorchDefault,
         Init bias_init = Init::TorchDefault, double max_norm = 0);

  const Mat<T>& forward(const Mat<T>& x, Mode mode) override;
  const Mat<T>& backward(const Mat<T>& gy) override;
  void collect(Collector<T>& c, const std::string& prefix) override;
  Index in_features() const override { return in_; }
  Index out_features() const override { return out_; }
  nlohmann::json config() const override;

  // Mode::Infer with the layers that follow folded in (either may be null):
  //   y = act(a * (s W x) + c),  a = BatchNorm's eval scale (or 1),  c = a * b + BatchNorm's shift
  // One GEMM and one pass over y, in cache-sized column blocks. No backward may follow.
  // With half weights (Network::set_half_weights) and at most kHalfMaxColumns columns the
  // product reads the binary16 copy of W instead (nn/half.h).
  const Mat<T>& forward_infer(const Mat<T>& x, const BatchNorm1d<T>* bn, const Activation<T>* act);

  const Param<T>& weight() const { return weight_; }
  const Param<T>& bias() const { return bias_; }
  bool has_bias() const { return has_bias_; }

 private:
  T weight_scale(Mode mode);  // s above (1 without max_norm)
  bool use_half(Index columns);  // refreshes the half copy when the weights changed

  Index in_, out_;
  bool has_bias_;
  double max_norm_;
  Param<T> weight_, bias_;
  const uint64_t* param_version_ = nullptr;
  uint64_t scale_version_ = ~uint64_t(0);
  T scale_ = T(1), norm_ = T(0);
  uint64_t half_version_ = ~uint64_t(0);
  bool half_ok_ = false;  // the weights fit binary16
  const Mat<T>* x_ = nullptr;
  Mat<T> y_, dx_;
  Vec<T> fold_a_, fold_c_;  // forward_infer's per-output affine
};

}  // namespace stickbot::nn

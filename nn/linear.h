// nn/linear.h — fully connected layer, PyTorch nn.Linear semantics.
//
//   y = W x + b        W: out x in, b: out, x: in x N, y: out x N
//   dW = gy x^T,  db = sum_n gy,  dx = W^T gy
// Parameters "weight" (out x in, PyTorch layout in files) and "bias" (optional).
// Default initialiser: PyTorch's (U(+-1/sqrt(in)) for both); configurable.
#pragma once

#include "nn/module.h"

namespace stickbot::nn {

template <class T>
class Linear : public Module<T> {
 public:
  Linear(Index in, Index out, bool bias = true, Init weight_init = Init::TorchDefault,
         Init bias_init = Init::TorchDefault);

  const Mat<T>& forward(const Mat<T>& x, Mode mode) override;
  const Mat<T>& backward(const Mat<T>& gy) override;
  void collect(Collector<T>& c, const std::string& prefix) override;
  Index in_features() const override { return in_; }
  Index out_features() const override { return out_; }
  nlohmann::json config() const override;

  const Param<T>& weight() const { return weight_; }
  const Param<T>& bias() const { return bias_; }
  bool has_bias() const { return has_bias_; }

 private:
  Index in_, out_;
  bool has_bias_;
  Param<T> weight_, bias_;
  const Mat<T>* x_ = nullptr;
  Mat<T> y_, dx_;
};

}  // namespace stickbot::nn

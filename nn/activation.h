// nn/activation.h — elementwise activations with PyTorch definitions.
//
//   relu        max(0, x)
//   leaky_relu  x > 0 ? x : slope * x              (slope = param, default 0.01)
//   elu         x > 0 ? x : alpha * (e^x - 1)      (alpha = param, default 1)
//   softplus    log(1 + e^(beta x)) / beta         (beta = param, default 1; x where beta x > 20)
//   tanh, sigmoid, identity
// Derivatives use the saved input or output; identity returns its input without a copy.
#pragma once

#include <string>

#include "nn/module.h"

namespace stickbot::nn {

enum class Act { Identity, ReLU, LeakyReLU, ELU, Softplus, Tanh, Sigmoid };

std::string act_name(Act a);
Act parse_act(const std::string& name);  // throws std::invalid_argument listing valid names
double act_default_param(Act a);

template <class T>
using ActIn = Eigen::Ref<const Mat<T>, 0, Eigen::OuterStride<>>;
template <class T>
using ActOut = Eigen::Ref<Mat<T>, 0, Eigen::OuterStride<>>;

// y = act(x) elementwise (y resized to x's shape); the same kernels serve recurrent cells,
// whose per-time-step blocks are strided views (act_forward_into, y already shaped; y may be x).
template <class T>
void act_forward(Act a, T param, const Mat<T>& x, Mat<T>& y);
template <class T>
void act_forward_into(Act a, T param, const ActIn<T>& x, ActOut<T> y);
// dx = gy * act'(x), given x and y = act(x). dx may be gy.
template <class T>
void act_backward(Act a, T param, const Mat<T>& x, const Mat<T>& y, const Mat<T>& gy, Mat<T>& dx);
template <class T>
void act_backward_into(Act a, T param, const ActIn<T>& x, const ActIn<T>& y, const ActIn<T>& gy, ActOut<T> dx);

template <class T>
class Activation : public Module<T> {
 public:
  Activation(Act kind, Index features, double param);
  Activation(Act kind, Index features) : Activation(kind, features, act_default_param(kind)) {}

  const Mat<T>& forward(const Mat<T>& x, Mode mode) override;
  const Mat<T>& backward(const Mat<T>& gy) override;
  Index in_features() const override { return n_; }
  Index out_features() const override { return n_; }
  nlohmann::json config() const override;
  Act kind() const { return kind_; }
  double param() const { return param_; }

 private:
  Act kind_;
  Index n_;
  double param_;
  const Mat<T>* x_ = nullptr;
  Mat<T> y_, dx_;
};

}  // namespace stickbot::nn

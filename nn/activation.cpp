#include "nn/activation.h"

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "nn/act_kernels.h"
#include "nn/parallel.h"

namespace stickbot::nn {

namespace {
struct ActName { Act act; const char* name; double param; };
constexpr ActName kActs[] = {
    {Act::Identity, "identity", 0},   {Act::ReLU, "relu", 0},       {Act::LeakyReLU, "leaky_relu", 0.01},
    {Act::ELU, "elu", 1.0},           {Act::Softplus, "softplus", 1.0}, {Act::Tanh, "tanh", 0},
    {Act::Sigmoid, "sigmoid", 0},
};

// One kernel per activation over a column range; the switch runs once per range, not per element.
template <class T, class X, class Y>
void forward_block(Act a, T p, const X& x, Y&& y) {
  switch (a) {
    case Act::Identity: y = x; break;
    case Act::ReLU: y = x.cwiseMax(T(0)); break;
    case Act::LeakyReLU: y = x.unaryExpr(kernels::LeakyForward<T>{p}); break;
    case Act::ELU: y = x.unaryExpr(kernels::EluForward<T>{p}); break;
    case Act::Softplus: y = x.unaryExpr(kernels::SoftplusForward<T>{p}); break;
    case Act::Tanh: y = x.array().tanh().matrix(); break;
    case Act::Sigmoid: y = (T(1) / (T(1) + (-x.array()).exp())).matrix(); break;
  }
}

template <class T, class X, class Y, class G, class D>
void backward_block(Act a, T p, const X& x, const Y& y, const G& g, D&& dx) {
  switch (a) {
    case Act::Identity: dx = g; break;
    case Act::ReLU: dx = x.binaryExpr(g, kernels::LeakyBackward<T>{T(0)}); break;
    case Act::LeakyReLU: dx = x.binaryExpr(g, kernels::LeakyBackward<T>{p}); break;
    case Act::ELU: dx = x.binaryExpr(g, kernels::EluBackward<T>{p}); break;
    case Act::Softplus: dx = x.binaryExpr(g, kernels::SoftplusBackward<T>{p}); break;
    case Act::Tanh: dx = (g.array() * (T(1) - y.array().square())).matrix(); break;
    case Act::Sigmoid: dx = (g.array() * y.array() * (T(1) - y.array())).matrix(); break;
  }
}
}  // namespace

std::string act_name(Act a) {
  for (const auto& n : kActs) if (n.act == a) return n.name;
  return "identity";
}

double act_default_param(Act a) {
  for (const auto& n : kActs) if (n.act == a) return n.param;
  return 0;
}

Act parse_act(const std::string& name) {
  std::string valid;
  for (const auto& n : kActs) {
    if (name == n.name) return n.act;
    valid += std::string(valid.empty() ? "" : ", ") + n.name;
  }
  throw std::invalid_argument("unknown activation '" + name + "' (valid: " + valid + ")");
}

template <class T>
void act_forward_into(Act a, T p, const ActIn<T>& x, ActOut<T> y) {
  parallel_columns(x.cols(), x.rows(), [&](Index c0, Index c1) {
    forward_block(a, p, x.middleCols(c0, c1 - c0), y.middleCols(c0, c1 - c0));
  });
}

template <class T>
void act_forward(Act a, T p, const Mat<T>& x, Mat<T>& y) {
  ensure_shape(y, x.rows(), x.cols());
  act_forward_into<T>(a, p, x, y);
}

template <class T>
void act_backward_into(Act a, T p, const ActIn<T>& x, const ActIn<T>& y, const ActIn<T>& g, ActOut<T> dx) {
  parallel_columns(g.cols(), g.rows(), [&](Index c0, Index c1) {
    const Index n = c1 - c0;
    backward_block(a, p, x.middleCols(c0, n), y.middleCols(c0, n), g.middleCols(c0, n), dx.middleCols(c0, n));
  });
}

template <class T>
void act_backward(Act a, T p, const Mat<T>& x, const Mat<T>& y, const Mat<T>& g, Mat<T>& dx) {
  ensure_shape(dx, g.rows(), g.cols());
  act_backward_into<T>(a, p, x, y, g, dx);
}

template <class T>
Activation<T>::Activation(Act kind, Index features, double param) : kind_(kind), n_(features), param_(param) {}

template <class T>
const Mat<T>& Activation<T>::forward(const Mat<T>& x, Mode) {
  x_ = &x;
  if (kind_ == Act::Identity) return x;
  act_forward(kind_, T(param_), x, y_);
  return y_;
}

template <class T>
const Mat<T>& Activation<T>::backward(const Mat<T>& gy) {
  if (kind_ == Act::Identity) return gy;
  act_backward(kind_, T(param_), *x_, y_, gy, dx_);
  return dx_;
}

template <class T>
nlohmann::json Activation<T>::config() const {
  nlohmann::json j = {{"type", act_name(kind_)}, {"features", n_}};
  if (kind_ == Act::LeakyReLU) j["negative_slope"] = param_;
  if (kind_ == Act::ELU) j["alpha"] = param_;
  if (kind_ == Act::Softplus) j["beta"] = param_;
  return j;
}

#define STICKBOT_ACT_INSTANTIATE(T)                                                                       \
  template void act_forward<T>(Act, T, const Mat<T>&, Mat<T>&);                                           \
  template void act_forward_into<T>(Act, T, const ActIn<T>&, ActOut<T>);                                  \
  template void act_backward<T>(Act, T, const Mat<T>&, const Mat<T>&, const Mat<T>&, Mat<T>&);              \
  template void act_backward_into<T>(Act, T, const ActIn<T>&, const ActIn<T>&, const ActIn<T>&, ActOut<T>); \
  template class Activation<T>;
STICKBOT_ACT_INSTANTIATE(float)
STICKBOT_ACT_INSTANTIATE(double)

}  // namespace stickbot::nn

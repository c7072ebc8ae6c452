#include "nn/linear.h"

#include <nlohmann/json.hpp>

#include "nn/gemm.h"
#include "nn/init.h"

namespace stickbot::nn {

template <class T>
Linear<T>::Linear(Index in, Index out, bool bias, Init weight_init, Init bias_init)
    : in_(in), out_(out), has_bias_(bias) {
  weight_.rows = out; weight_.cols = in; weight_.matrix = true;
  weight_.init = weight_init; weight_.fan_in = in; weight_.fan_out = out;
  bias_.rows = out; bias_.init = bias_init; bias_.fan_in = in; bias_.fan_out = out;
}

template <class T>
void Linear<T>::collect(Collector<T>& c, const std::string& prefix) {
  c.param(prefix + "weight", weight_);
  if (has_bias_) c.param(prefix + "bias", bias_);
}

template <class T>
const Mat<T>& Linear<T>::forward(const Mat<T>& x, Mode) {
  eigen_assert(x.rows() == in_);
  x_ = &x;
  ensure_shape(y_, out_, x.cols());
  if (has_bias_) {
    y_.colwise() = bias_.v();           // y = b, then y += W x in the same GEMM
    gemm_nn<T>(y_, weight_.W(), x, T(1));
  } else {
    gemm_nn<T>(y_, weight_.W(), x);
  }
  return y_;
}

template <class T>
const Mat<T>& Linear<T>::backward(const Mat<T>& gy) {
  const Mat<T>& x = *x_;
  gemm_nt<T>(weight_.dW(), gy, x);      // dW = gy x^T
  if (has_bias_) bias_.dv() = gy.rowwise().sum();
  if (!this->needs_input_grad_) return dx_;
  ensure_shape(dx_, in_, gy.cols());
  gemm_tn<T>(dx_, weight_.W(), gy);     // dx = W^T gy
  return dx_;
}

template <class T>
nlohmann::json Linear<T>::config() const {
  return {{"type", "linear"}, {"in", in_}, {"out", out_}, {"bias", has_bias_},
          {"init", init_name(weight_.init)}, {"bias_init", init_name(bias_.init)}};
}

template class Linear<float>;
template class Linear<double>;

}  // namespace stickbot::nn

#include "nn/linear.h"

#include <nlohmann/json.hpp>
#include <type_traits>

#include "nn/gemm.h"
#include "nn/half.h"
#include "nn/init.h"
#include "nn/parallel.h"

namespace stickbot::nn {

template <class T>
Linear<T>::Linear(Index in, Index out, bool bias, Init weight_init, Init bias_init, double max_norm)
    : in_(in), out_(out), has_bias_(bias), max_norm_(max_norm) {
  weight_.rows = out; weight_.cols = in; weight_.matrix = true;
  weight_.init = weight_init; weight_.fan_in = in; weight_.fan_out = out;
  bias_.rows = out; bias_.init = bias_init; bias_.fan_in = in; bias_.fan_out = out;
}

template <class T>
void Linear<T>::collect(Collector<T>& c, const std::string& prefix) {
  c.param(prefix + "weight", weight_);
  if (has_bias_) c.param(prefix + "bias", bias_);
  param_version_ = c.param_version();
}

template <class T>
T Linear<T>::weight_scale(Mode mode) {
  if (max_norm_ <= 0) return T(1);
  const uint64_t v = param_version_ ? *param_version_ : 0;
  if (mode == Mode::Train || v != scale_version_ || !param_version_) {
    norm_ = weight_.W().norm();
    scale_ = norm_ > T(max_norm_) ? T(max_norm_) / norm_ : T(1);
    scale_version_ = v;
  }
  return scale_;
}

template <class T>
const Mat<T>& Linear<T>::forward(const Mat<T>& x, Mode mode) {
  eigen_assert(x.rows() == in_);
  x_ = &x;
  ensure_shape(y_, out_, x.cols());
  const T s = weight_scale(mode);
  if (has_bias_) {
    // y = b, then y += s W x in the same GEMM (the broadcast is a full pass over y: threaded)
    parallel_columns(y_.cols(), y_.rows(), [&](Index c0, Index c1) { y_.middleCols(c0, c1 - c0).colwise() = bias_.v(); });
    gemm_nn<T>(y_, weight_.W(), x, T(1), s);
  } else {
    gemm_nn<T>(y_, weight_.W(), x, T(0), s);
  }
  return y_;
}

template <class T>
bool Linear<T>::use_half(Index columns) {
  if constexpr (!std::is_same_v<T, float>) {
    return false;
  } else {
    if (!weight_.half || columns > kHalfMaxColumns) return false;
    const uint64_t v = param_version_ ? *param_version_ : 0;
    if (v != half_version_ || !param_version_) {
      const auto W = weight_.v();
      half_ok_ = W.allFinite() && W.cwiseAbs().maxCoeff() <= kHalfMax;
      if (half_ok_) to_half(weight_.value, weight_.size(), weight_.half);
      half_version_ = v;
    }
    return half_ok_;
  }
}

template <class T>
const Mat<T>& Linear<T>::forward_infer(const Mat<T>& x, const BatchNorm1d<T>* bn, const Activation<T>* act) {
  eigen_assert(x.rows() == in_);
  x_ = nullptr;
  ensure_shape(y_, out_, x.cols());
  const T s = weight_scale(Mode::Infer);
  const bool half = use_half(x.cols());
  if constexpr (std::is_same_v<T, float>) {
    if (half) half_gemv(weight_.half, out_, in_, x.data(), x.rows(), x.cols(), y_.data(), y_.rows());  // y = W x
  }
  if (!half) gemm_nn<T>(y_, weight_.W(), x, T(0), s);  // y = s W x
  if (bn) {
    bn->eval_affine(fold_a_, fold_c_);
    if (has_bias_) fold_c_ += fold_a_.cwiseProduct(bias_.v());
  } else {
    fold_a_.setOnes(out_);
    if (has_bias_) fold_c_ = bias_.v();
    else fold_c_.setZero(out_);
  }
  if (half) fold_a_ *= s;  // the half product left the max-norm scale out
  // Blocks of 64 columns (out x 64 values: L2-sized for 1024 outputs) so the affine and the
  // activation read y from cache, not memory.
  constexpr Index kBlock = 64;
  const T p = act ? T(act->param()) : T(0);
  parallel_columns(y_.cols(), y_.rows(), [&](Index c0, Index c1) {
    for (Index b = c0; b < c1; b += kBlock) {
      auto yb = y_.middleCols(b, std::min(kBlock, c1 - b));
      yb.array() = (yb.array().colwise() * fold_a_.array()).colwise() + fold_c_.array();
      if (act) act_forward_into<T>(act->kind(), p, yb, yb);
    }
  });
  return y_;
}

template <class T>
const Mat<T>& Linear<T>::backward(const Mat<T>& gy) {
  const Mat<T>& x = *x_;
  gemm_nt<T>(weight_.dW(), gy, x);      // dW = G = gy x^T
  const T s = scale_;                   // set by the forward pass
  if (s < T(1)) {                       // through the clip: dW = s G - (c <G,W> / ||W||^3) W
    auto dW = weight_.dW();
    const auto W = weight_.W();
    const T k = T(max_norm_) * dW.cwiseProduct(W).sum() / (norm_ * norm_ * norm_);
    dW = s * dW - k * W;
  }
  if (has_bias_) bias_.dv() = gy.rowwise().sum();
  if (!this->needs_input_grad_) return dx_;
  ensure_shape(dx_, in_, gy.cols());
  gemm_tn<T>(dx_, weight_.W(), gy, T(0), s);  // dx = s W^T gy
  return dx_;
}

template <class T>
nlohmann::json Linear<T>::config() const {
  return {{"type", "linear"}, {"in", in_}, {"out", out_}, {"bias", has_bias_},
          {"init", init_name(weight_.init)}, {"bias_init", init_name(bias_.init)}, {"max_norm", max_norm_}};
}

template class Linear<float>;
template class Linear<double>;

}  // namespace stickbot::nn

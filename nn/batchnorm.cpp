#include "nn/batchnorm.h"

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "nn/parallel.h"

namespace stickbot::nn {

template <class T>
BatchNorm1d<T>::BatchNorm1d(Index features, double eps, double momentum, bool affine)
    : n_(features), eps_(eps), momentum_(momentum), affine_(affine) {
  gamma_.rows = beta_.rows = features;
  gamma_.init = Init::Ones;
  beta_.init = Init::Zeros;
  running_mean_.size = running_var_.size = features;
  running_var_.fill = T(1);
  batches_.size = 1;
  batches_.integer = true;
}

template <class T>
void BatchNorm1d<T>::collect(Collector<T>& c, const std::string& prefix) {
  if (affine_) {
    c.param(prefix + "weight", gamma_);
    c.param(prefix + "bias", beta_);
  }
  c.buffer(prefix + "running_mean", running_mean_);
  c.buffer(prefix + "running_var", running_var_);
  c.buffer(prefix + "num_batches_tracked", batches_);
}

template <class T>
void BatchNorm1d<T>::eval_affine(Vec<T>& scale, Vec<T>& shift) const {
  scale = (running_var_.v().array() + T(eps_)).rsqrt();
  if (affine_) scale.array() *= gamma_.v().array();
  shift = -running_mean_.v().cwiseProduct(scale);
  if (affine_) shift += beta_.v();
}

template <class T>
const Mat<T>& BatchNorm1d<T>::forward(const Mat<T>& x, Mode mode) {
  eigen_assert(x.rows() == n_);
  mode_ = mode;
  x_ = &x;
  const Index N = x.cols();
  ensure_shape(y_, n_, N);
  if (mode != Mode::Train) {
    eval_affine(scale_, shift_);
    parallel_columns(N, n_, [&](Index c0, Index c1) {
      auto ys = y_.middleCols(c0, c1 - c0);
      ys.noalias() = (x.middleCols(c0, c1 - c0).array().colwise() * scale_.array()).matrix();
      ys.colwise() += shift_;
    });
    return y_;
  }
  if (N < 2) throw std::invalid_argument("BatchNorm1d: training needs a batch of at least 2 samples");
  mean_ = x.rowwise().mean();
  ensure_shape(xhat_, n_, N);
  xhat_.noalias() = x.colwise() - mean_;
  var_ = xhat_.array().square().rowwise().sum().matrix() / T(N);  // biased
  istd_ = (var_.array() + T(eps_)).rsqrt();
  xhat_.array().colwise() *= istd_.array();
  if (affine_) {
    y_.noalias() = (xhat_.array().colwise() * gamma_.v().array()).matrix();
    y_.colwise() += beta_.v();
  } else {
    y_ = xhat_;
  }
  const T m = T(momentum_);
  running_mean_.v() = (T(1) - m) * running_mean_.v() + m * mean_;
  running_var_.v() = (T(1) - m) * running_var_.v() + (m * T(N) / T(N - 1)) * var_;
  batches_.value[0] += T(1);
  return y_;
}

template <class T>
const Mat<T>& BatchNorm1d<T>::backward(const Mat<T>& gy) {
  const Index N = gy.cols();
  ensure_shape(dx_, n_, N);
  if (mode_ != Mode::Train) {  // y = scale * x + shift, scale = gamma * rstd
    if (affine_) {
      var_ = (running_var_.v().array() + T(eps_)).rsqrt();  // rstd
      gamma_.dv() = (gy.cwiseProduct(x_->colwise() - running_mean_.v())).rowwise().sum().cwiseProduct(var_);
      beta_.dv() = gy.rowwise().sum();
    }
    parallel_columns(N, n_, [&](Index c0, Index c1) {
      dx_.middleCols(c0, c1 - c0).noalias() =
          (gy.middleCols(c0, c1 - c0).array().colwise() * scale_.array()).matrix();
    });
    return dx_;
  }
  sum_g_ = gy.rowwise().sum();
  sum_gx_ = gy.cwiseProduct(xhat_).rowwise().sum();
  if (affine_) {
    gamma_.dv() = sum_gx_;
    beta_.dv() = sum_g_;
  }
  // dx = gamma * istd / N * (N gy - sum_g - xhat * sum_gx)
  scale_ = istd_ / T(N);
  if (affine_) scale_.array() *= gamma_.v().array();
  parallel_columns(N, n_, [&](Index c0, Index c1) {
    for (Index c = c0; c < c1; ++c)
      dx_.col(c).array() = scale_.array() * (T(N) * gy.col(c).array() - sum_g_.array() -
                                             xhat_.col(c).array() * sum_gx_.array());
  });
  return dx_;
}

template <class T>
nlohmann::json BatchNorm1d<T>::config() const {
  return {{"type", "batchnorm1d"}, {"features", n_}, {"eps", eps_}, {"momentum", momentum_},
          {"affine", affine_}};
}

template class BatchNorm1d<float>;
template class BatchNorm1d<double>;

}  // namespace stickbot::nn

#include "nn/loss.h"

#include <cmath>
#include <stdexcept>

namespace stickbot::nn {

namespace {
template <class T>
void check(const Mat<T>& p, const Mat<T>& t, const Mat<T>* w) {
  if (p.rows() != t.rows() || p.cols() != t.cols())
    throw std::invalid_argument("loss: prediction is " + std::to_string(p.rows()) + "x" + std::to_string(p.cols()) +
                                " but target is " + std::to_string(t.rows()) + "x" + std::to_string(t.cols()));
  if (w && (w->cols() != p.cols() || (w->rows() != 1 && w->rows() != p.rows())))
    throw std::invalid_argument("loss: weights must be 1 x N or R x N (" + std::to_string(p.rows()) + " x " +
                                std::to_string(p.cols()) + ")");
}

// grad_ = f(p - t) * weights, returns sum of grad_ * (p - t) style total via `value`, and the
// denominator (R N, or the total weight): the elementwise losses share this.
template <class T>
T denominator(const Mat<T>& p, const Mat<T>* w) {
  if (!w) return T(p.rows()) * T(p.cols());
  const T s = w->rows() == 1 ? T(p.rows()) * w->sum() : w->sum();
  return std::max(s, T(1e-30));
}

template <class T>
void apply_weights(Mat<T>& g, const Mat<T>* w) {
  if (!w) return;
  if (w->rows() == 1) g.array().rowwise() *= w->row(0).array();
  else g.array() *= w->array();
}
}  // namespace

template <class T>
T wrap_angle(T a) {
  const T two_pi = T(2 * M_PI);
  a = std::fmod(a + T(M_PI), two_pi);
  if (a <= T(0)) a += two_pi;
  return a - T(M_PI);
}

template <class T>
T MSELoss<T>::forward(const Mat<T>& p, const Mat<T>& t, const Mat<T>* w) {
  check(p, t, w);
  const T denom = denominator(p, w);
  ensure_shape(this->grad_, p.rows(), p.cols());
  this->grad_ = p - t;
  apply_weights(this->grad_, w);
  const T loss = (p - t).cwiseProduct(this->grad_).sum() / denom;
  this->grad_ *= T(2) / denom;
  return loss;
}

template <class T>
T WeightedMSELoss<T>::forward(const Mat<T>& p, const Mat<T>& t, const Mat<T>* w) {
  check(p, t, w);
  if (w_.size() != p.rows())
    throw std::invalid_argument("weighted_mse: " + std::to_string(w_.size()) + " output weights for " +
                                std::to_string(p.rows()) + " outputs");
  const T denom = denominator(p, w);
  ensure_shape(this->grad_, p.rows(), p.cols());
  this->grad_ = w_.asDiagonal() * (p - t);
  apply_weights(this->grad_, w);
  const T loss = (p - t).cwiseProduct(this->grad_).sum() / denom;
  this->grad_ *= T(2) / denom;
  return loss;
}

template <class T>
T L1Loss<T>::forward(const Mat<T>& p, const Mat<T>& t, const Mat<T>* w) {
  check(p, t, w);
  const T denom = denominator(p, w);
  ensure_shape(this->grad_, p.rows(), p.cols());
  this->grad_ = (p - t).cwiseSign();
  apply_weights(this->grad_, w);
  const T loss = (p - t).cwiseProduct(this->grad_).sum() / denom;
  this->grad_ /= denom;
  return loss;
}

template <class T>
T AngularMSELoss<T>::forward(const Mat<T>& p, const Mat<T>& t, const Mat<T>* w) {
  check(p, t, w);
  const T denom = denominator(p, w);
  ensure_shape(this->grad_, p.rows(), p.cols());
  Mat<T>& d = this->grad_;
  d = (p - t).unaryExpr([](T x) { return wrap_angle(x); });
  const T sum = !w ? d.squaredNorm()
                : w->rows() == 1 ? d.colwise().squaredNorm().cwiseProduct(w->row(0)).sum()
                                 : (d.array().square() * w->array()).sum();
  apply_weights(d, w);
  d *= T(2) / denom;
  return sum / denom;
}

template <class T>
T MPJPELoss<T>::forward(const Mat<T>& p, const Mat<T>& t, const Mat<T>* w) {
  check(p, t, w);
  if (p.rows() % d_ != 0)
    throw std::invalid_argument("mpjpe: " + std::to_string(p.rows()) + " outputs are not joints of " +
                                std::to_string(d_) + " coordinates");
  const Index J = p.rows() / d_;
  auto weight = [&](Index j, Index n) { return !w ? T(1) : w->rows() == 1 ? (*w)(0, n) : (*w)(j * d_, n); };
  T denom = 0;
  for (Index n = 0; n < p.cols(); ++n)
    for (Index j = 0; j < J; ++j) denom += weight(j, n);
  denom = std::max(denom, T(1e-30));
  ensure_shape(this->grad_, p.rows(), p.cols());
  T total = 0;
  for (Index n = 0; n < p.cols(); ++n) {
    for (Index j = 0; j < J; ++j) {
      const T wn = weight(j, n);
      const auto diff = p.col(n).segment(j * d_, d_) - t.col(n).segment(j * d_, d_);
      const T dist = diff.norm();
      total += wn * dist;
      auto g = this->grad_.col(n).segment(j * d_, d_);
      if (dist > T(0)) g = diff * (wn / (dist * denom));
      else g.setZero();
    }
  }
  return total / denom;
}

template <class T>
std::unique_ptr<Loss<T>> make_loss(const std::string& name, const Vec<T>& output_weights) {
  if (name == "mse") return std::make_unique<MSELoss<T>>();
  if (name == "l1") return std::make_unique<L1Loss<T>>();
  if (name == "angular_mse") return std::make_unique<AngularMSELoss<T>>();
  if (name == "mpjpe") return std::make_unique<MPJPELoss<T>>();
  if (name == "weighted_mse") {
    if (output_weights.size() == 0) throw std::invalid_argument("weighted_mse needs output weights");
    return std::make_unique<WeightedMSELoss<T>>(output_weights);
  }
  throw std::invalid_argument("unknown loss '" + name + "' (valid: mse, weighted_mse, l1, angular_mse, mpjpe)");
}

template float wrap_angle<float>(float);
template double wrap_angle<double>(double);
template class MSELoss<float>;
template class MSELoss<double>;
template class WeightedMSELoss<float>;
template class WeightedMSELoss<double>;
template class L1Loss<float>;
template class L1Loss<double>;
template class AngularMSELoss<float>;
template class AngularMSELoss<double>;
template class MPJPELoss<float>;
template class MPJPELoss<double>;
template std::unique_ptr<Loss<float>> make_loss<float>(const std::string&, const Vec<float>&);
template std::unique_ptr<Loss<double>> make_loss<double>(const std::string&, const Vec<double>&);

}  // namespace stickbot::nn

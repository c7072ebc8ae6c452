#include "nn/loss.h"

#include <stdexcept>

namespace stickbot::nn {

namespace {
template <class T>
void check(const Mat<T>& p, const Mat<T>& t, const Vec<T>* w) {
  if (p.rows() != t.rows() || p.cols() != t.cols())
    throw std::invalid_argument("loss: prediction is " + std::to_string(p.rows()) + "x" + std::to_string(p.cols()) +
                                " but target is " + std::to_string(t.rows()) + "x" + std::to_string(t.cols()));
  if (w && w->size() != p.cols()) throw std::invalid_argument("loss: sample weights must have one entry per column");
}

// Sum of the per-column weights (N without weights); the mean divides by it.
template <class T>
T weight_sum(const Mat<T>& p, const Vec<T>* w) {
  return w ? std::max(w->sum(), T(1e-30)) : T(p.cols());
}
}  // namespace

template <class T>
T MSELoss<T>::forward(const Mat<T>& p, const Mat<T>& t, const Vec<T>* w) {
  check(p, t, w);
  const T denom = T(p.rows()) * weight_sum(p, w);
  ensure_shape(this->grad_, p.rows(), p.cols());
  this->grad_ = p - t;
  if (w) this->grad_ *= w->asDiagonal();
  const T loss = (p - t).cwiseProduct(this->grad_).sum() / denom;
  this->grad_ *= T(2) / denom;
  return loss;
}

template <class T>
T WeightedMSELoss<T>::forward(const Mat<T>& p, const Mat<T>& t, const Vec<T>* w) {
  check(p, t, w);
  if (w_.size() != p.rows())
    throw std::invalid_argument("weighted_mse: " + std::to_string(w_.size()) + " output weights for " +
                                std::to_string(p.rows()) + " outputs");
  const T denom = T(p.rows()) * weight_sum(p, w);
  ensure_shape(this->grad_, p.rows(), p.cols());
  this->grad_ = w_.asDiagonal() * (p - t);
  if (w) this->grad_ *= w->asDiagonal();
  const T loss = (p - t).cwiseProduct(this->grad_).sum() / denom;
  this->grad_ *= T(2) / denom;
  return loss;
}

template <class T>
T L1Loss<T>::forward(const Mat<T>& p, const Mat<T>& t, const Vec<T>* w) {
  check(p, t, w);
  const T denom = T(p.rows()) * weight_sum(p, w);
  ensure_shape(this->grad_, p.rows(), p.cols());
  this->grad_ = (p - t).cwiseSign();
  if (w) this->grad_ *= w->asDiagonal();
  const T loss = (p - t).cwiseProduct(this->grad_).sum() / denom;
  this->grad_ /= denom;
  return loss;
}

template <class T>
T MPJPELoss<T>::forward(const Mat<T>& p, const Mat<T>& t, const Vec<T>* w) {
  check(p, t, w);
  if (p.rows() % d_ != 0)
    throw std::invalid_argument("mpjpe: " + std::to_string(p.rows()) + " outputs are not joints of " +
                                std::to_string(d_) + " coordinates");
  const Index J = p.rows() / d_;
  const T denom = T(J) * weight_sum(p, w);
  ensure_shape(this->grad_, p.rows(), p.cols());
  T total = 0;
  for (Index n = 0; n < p.cols(); ++n) {
    const T wn = w ? (*w)(n) : T(1);
    for (Index j = 0; j < J; ++j) {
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
  if (name == "mpjpe") return std::make_unique<MPJPELoss<T>>();
  if (name == "weighted_mse") {
    if (output_weights.size() == 0) throw std::invalid_argument("weighted_mse needs output weights");
    return std::make_unique<WeightedMSELoss<T>>(output_weights);
  }
  throw std::invalid_argument("unknown loss '" + name + "' (valid: mse, weighted_mse, l1, mpjpe)");
}

template class MSELoss<float>;
template class MSELoss<double>;
template class WeightedMSELoss<float>;
template class WeightedMSELoss<double>;
template class L1Loss<float>;
template class L1Loss<double>;
template class MPJPELoss<float>;
template class MPJPELoss<double>;
template std::unique_ptr<Loss<float>> make_loss<float>(const std::string&, const Vec<float>&);
template std::unique_ptr<Loss<double>> make_loss<double>(const std::string&, const Vec<double>&);

}  // namespace stickbot::nn

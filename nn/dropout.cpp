#include "nn/dropout.h"

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "nn/parallel.h"
#include "nn/rng.h"

namespace stickbot::nn {

template <class T>
void dropout_mask(Mat<T>& mask, double p, uint64_t call_seed, Index first_element) {
  // Keep an element when a 32-bit uniform integer is >= p * 2^32.
  const uint64_t threshold = uint64_t(p * 4294967296.0);
  const T keep_scale = T(1.0 / (1.0 - p));
  T* m = mask.data();
  const uint64_t base = uint64_t(first_element);
  parallel_range(mask.size(), [&](Index i0, Index i1) {
    for (Index i = i0; i < i1; ++i)  // branch-free; vectorises
      m[i] = keep_scale * T((counter_u64(call_seed, base + uint64_t(i)) >> 32) >= threshold);
  });
}

template <class T>
Dropout<T>::Dropout(Index features, double p) : n_(features), p_(p) {
  if (!(p >= 0 && p < 1)) throw std::invalid_argument("Dropout: p must be in [0, 1)");
}

template <class T>
void Dropout<T>::collect(Collector<T>& c, const std::string& prefix) {
  seed_ = c.stream_seed(prefix + "dropout");
  random_step_ = c.random_step();
}

template <class T>
const Mat<T>& Dropout<T>::forward(const Mat<T>& x, Mode mode) {
  active_ = mode == Mode::Train && p_ > 0;
  if (!active_) return x;
  ensure_shape(mask_, x.rows(), x.cols());
  ensure_shape(y_, x.rows(), x.cols());
  dropout_mask(mask_, p_, splitmix64(seed_ + (random_step_ ? *random_step_ : 0)), this->column_offset_ * x.rows());
  y_.array() = x.array() * mask_.array();
  return y_;
}

template <class T>
const Mat<T>& Dropout<T>::backward(const Mat<T>& gy) {
  if (!active_) return gy;
  ensure_shape(dx_, gy.rows(), gy.cols());
  dx_.array() = gy.array() * mask_.array();
  return dx_;
}

template <class T>
nlohmann::json Dropout<T>::config() const {
  return {{"type", "dropout"}, {"features", n_}, {"p", p_}};
}

template void dropout_mask<float>(Mat<float>&, double, uint64_t, Index);
template void dropout_mask<double>(Mat<double>&, double, uint64_t, Index);
template class Dropout<float>;
template class Dropout<double>;

}  // namespace stickbot::nn

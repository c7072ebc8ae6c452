#include "nn/weight_average.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace stickbot::nn {

template <class T>
WeightAverage<T>::WeightAverage(Network<T>& net, double decay) : decay_(decay) {
  if (!(decay > 0 && decay < 1)) throw std::invalid_argument("WeightAverage: decay must be in (0, 1)");
  avg_ = Eigen::Map<const Vec<T>>(net.params(), net.flat_size());
}

template <class T>
void WeightAverage<T>::update(Network<T>& net) {
  ++t_;
  const T d = T(std::min(decay_, double(1 + t_) / double(10 + t_)));
  const T* p = net.params();
  T* a = avg_.data();
  for (Index i = 0; i < avg_.size(); ++i) a[i] = d * a[i] + (T(1) - d) * p[i];
}

template <class T>
void WeightAverage<T>::swap(Network<T>& net) {
  std::swap_ranges(avg_.data(), avg_.data() + avg_.size(), net.params());
  net.touch_params();
}

template <class T>
void WeightAverage<T>::restore(const Vec<T>& values, int64_t updates) {
  if (values.size() != avg_.size())
    throw std::invalid_argument("WeightAverage: " + std::to_string(values.size()) + " averaged values for a network of " +
                                std::to_string(avg_.size()));
  avg_ = values;
  t_ = updates;
}

template class WeightAverage<float>;
template class WeightAverage<double>;

}  // namespace stickbot::nn

#include "nn/network.h"

#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "nn/builder.h"
#include "nn/init.h"

namespace stickbot::nn {

template <class T>
FlatBuffer<T>::FlatBuffer(Index n) : n_(n) {
  const size_t bytes = ((size_t(std::max<Index>(n, 1)) * sizeof(T) + 63) / 64) * 64;
  T* p = static_cast<T*>(std::aligned_alloc(64, bytes));
  if (!p) throw std::bad_alloc();
  std::memset(p, 0, bytes);
  ptr_.reset(p);
}

template <class T>
void FlatBuffer<T>::Free::operator()(T* p) const { std::free(p); }

template <class T>
uint64_t Collector<T>::stream_seed(const std::string& full_name) const {
  return splitmix64(seed_ ^ hash_string(full_name));
}

template <class T>
Network<T>::Network(ModulePtr<T> root, uint64_t seed) : root_(std::move(root)), seed_(seed) {
  bind();
  reset(seed);
}

template <class T>
Network<T>::Network(const nlohmann::json& architecture, uint64_t seed)
    : Network(build_module<T>(architecture), seed) {}

namespace {
constexpr Index kAlign = 64;
template <class T>
Index padded(Index n) {
  const Index per = kAlign / Index(sizeof(T));
  return (n + per - 1) / per * per;
}
}  // namespace

template <class T>
void Network<T>::bind() {
  Collector<T> c(seed_, &random_step_, &param_version_);
  root_->collect(c, "");
  param_list_ = c.params();
  buffer_list_ = c.buffers();
  std::set<std::string> names;
  Index n = 0, nb = 0;
  for (Param<T>* p : param_list_) {
    if (!names.insert(p->name).second) throw std::invalid_argument("network: two parameters named '" + p->name + "'");
    p->offset = n;
    n += padded<T>(p->size());
    num_params_ += p->size();
  }
  for (Buffer<T>* b : buffer_list_) {
    if (!names.insert(b->name).second) throw std::invalid_argument("network: two tensors named '" + b->name + "'");
    b->offset = nb;
    nb += padded<T>(b->size);
  }
  params_ = FlatBuffer<T>(n);
  grads_ = FlatBuffer<T>(n);
  buffers_ = FlatBuffer<T>(nb);
  for (Param<T>* p : param_list_) {
    p->value = params_.data() + p->offset;
    p->grad = grads_.data() + p->offset;
  }
  for (Buffer<T>* b : buffer_list_) b->value = buffers_.data() + b->offset;
  root_->set_needs_input_grad(false);
}

template <class T>
void Network<T>::reset(uint64_t seed) {
  seed_ = seed;
  // Each tensor draws from its own stream keyed by its name: adding a layer does not change
  // the initial weights of the others.
  for (Param<T>* p : param_list_) {
    Rng rng(splitmix64(seed ^ hash_string(p->name)));
    initialize(*p, rng);
  }
  for (Buffer<T>* b : buffer_list_) b->v().setConstant(b->fill);
  touch_params();
  // Dropout streams depend on the seed too.
  random_step_ = 0;
  Collector<T> c(seed_, &random_step_, &param_version_);
  root_->collect(c, "");
}

template <class T>
const Mat<T>& Network<T>::forward(const Mat<T>& x, Mode mode, Index steps) {
  if (x.rows() != root_->in_features())
    throw std::invalid_argument("network: input has " + std::to_string(x.rows()) + " features, expected " +
                                std::to_string(root_->in_features()));
  if (steps < 1 || x.cols() % steps != 0)
    throw std::invalid_argument("network: " + std::to_string(x.cols()) + " columns are not a whole number of " +
                                std::to_string(steps) + "-step sequences");
  if (steps != steps_) {
    root_->set_steps(steps);
    steps_ = steps;
  }
  if (mode == Mode::Train) touch_params();  // training changes weights between passes
  const Mat<T>& y = root_->forward(x, mode);
  if (mode == Mode::Train) ++random_step_;
  return y;
}

template <class T>
const Mat<T>& Network<T>::backward(const Mat<T>& grad_out) {
  return root_->backward(grad_out);
}

template <class T>
nlohmann::json Network<T>::architecture() const { return root_->config(); }

template <class T>
Param<T>* Network<T>::find_param(const std::string& name) const {
  for (Param<T>* p : param_list_) if (p->name == name) return p;
  return nullptr;
}

template <class T>
Buffer<T>* Network<T>::find_buffer(const std::string& name) const {
  for (Buffer<T>* b : buffer_list_) if (b->name == name) return b;
  return nullptr;
}

template class FlatBuffer<float>;
template class FlatBuffer<double>;
template class Collector<float>;
template class Collector<double>;
template class Network<float>;
template class Network<double>;

}  // namespace stickbot::nn

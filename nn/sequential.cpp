#include "nn/sequential.h"

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "nn/parallel.h"

namespace stickbot::nn {

template <class T>
Sequential<T>& Sequential<T>::add(ModulePtr<T> m, std::string name) {
  if (!children_.empty() && children_.back()->out_features() != m->in_features())
    throw std::invalid_argument("Sequential: layer " + std::to_string(children_.size()) + " takes " +
                                std::to_string(m->in_features()) + " features but the previous layer gives " +
                                std::to_string(children_.back()->out_features()));
  names_.push_back(name.empty() ? std::to_string(children_.size()) : std::move(name));
  children_.push_back(std::move(m));
  return *this;
}

template <class T>
const Mat<T>& Sequential<T>::forward(const Mat<T>& x, Mode mode) {
  const Mat<T>* h = &x;
  for (auto& c : children_) h = &c->forward(*h, mode);
  return *h;
}

template <class T>
const Mat<T>& Sequential<T>::backward(const Mat<T>& gy) {
  const Mat<T>* g = &gy;
  for (size_t i = children_.size(); i-- > 0;) g = &children_[i]->backward(*g);
  return *g;
}

template <class T>
const Mat<T>& Sequential<T>::step(const Mat<T>& x_t) {
  const Mat<T>* h = &x_t;
  for (auto& c : children_) h = &c->step(*h);
  return *h;
}

template <class T>
bool Sequential<T>::couples_batch() const {
  for (const auto& c : children_)
    if (c->couples_batch()) return true;
  return false;
}

template <class T>
void Sequential<T>::reset_state() {
  for (auto& c : children_) c->reset_state();
}

template <class T>
void Sequential<T>::collect(Collector<T>& c, const std::string& prefix) {
  for (size_t i = 0; i < children_.size(); ++i) children_[i]->collect(c, prefix + names_[i] + ".");
}

template <class T>
Index Sequential<T>::in_features() const { return children_.empty() ? 0 : children_.front()->in_features(); }
template <class T>
Index Sequential<T>::out_features() const { return children_.empty() ? 0 : children_.back()->out_features(); }

template <class T>
void Sequential<T>::set_steps(Index steps) {
  for (auto& c : children_) {
    c->set_steps(steps);
    steps = c->out_steps(steps);
  }
}

template <class T>
Index Sequential<T>::out_steps(Index steps) const {
  for (const auto& c : children_) steps = c->out_steps(steps);
  return steps;
}

template <class T>
void Sequential<T>::set_needs_input_grad(bool needed) {
  this->needs_input_grad_ = needed;
  if (!children_.empty()) children_.front()->set_needs_input_grad(needed);
}

template <class T>
nlohmann::json Sequential<T>::config() const {
  nlohmann::json layers = nlohmann::json::array();
  for (size_t i = 0; i < children_.size(); ++i) {
    nlohmann::json j = children_[i]->config();
    if (names_[i] != std::to_string(i)) j["name"] = names_[i];
    layers.push_back(std::move(j));
  }
  return {{"type", "sequential"}, {"layers", std::move(layers)}};
}

template <class T>
Residual<T>::Residual(ModulePtr<T> body) : body_(std::move(body)) {
  if (body_->in_features() != body_->out_features())
    throw std::invalid_argument("Residual: body maps " + std::to_string(body_->in_features()) + " to " +
                                std::to_string(body_->out_features()) + " features; they must be equal");
}

template <class T>
const Mat<T>& Residual<T>::forward(const Mat<T>& x, Mode mode) {
  const Mat<T>& f = body_->forward(x, mode);
  ensure_shape(y_, x.rows(), x.cols());
  parallel_columns(x.cols(), x.rows(), [&](Index c0, Index c1) {
    y_.middleCols(c0, c1 - c0) = x.middleCols(c0, c1 - c0) + f.middleCols(c0, c1 - c0);
  });
  return y_;
}

template <class T>
const Mat<T>& Residual<T>::step(const Mat<T>& x_t) {
  const Mat<T>& f = body_->step(x_t);
  ensure_shape(y_, x_t.rows(), x_t.cols());
  y_ = x_t + f;
  return y_;
}

template <class T>
const Mat<T>& Residual<T>::backward(const Mat<T>& gy) {
  const Mat<T>& gb = body_->backward(gy);
  ensure_shape(dx_, gy.rows(), gy.cols());
  parallel_columns(gy.cols(), gy.rows(), [&](Index c0, Index c1) {
    dx_.middleCols(c0, c1 - c0) = gy.middleCols(c0, c1 - c0) + gb.middleCols(c0, c1 - c0);
  });
  return dx_;
}

template <class T>
void Residual<T>::collect(Collector<T>& c, const std::string& prefix) { body_->collect(c, prefix); }

template <class T>
nlohmann::json Residual<T>::config() const {
  return {{"type", "residual"}, {"body", body_->config()}};
}

template class Sequential<float>;
template class Sequential<double>;
template class Residual<float>;
template class Residual<double>;

}  // namespace stickbot::nn

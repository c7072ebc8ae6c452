#include "nn/sequential.h"

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "nn/dropout.h"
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
  planned_ = false;
  fused_.clear();
  return *this;
}

template <class T>
const Mat<T>& Sequential<T>::forward(const Mat<T>& x, Mode mode) {
  last_infer_ = mode == Mode::Infer;
  if (last_infer_) return forward_infer(x);
  const Mat<T>* h = &x;
  for (auto& c : children_) h = &c->forward(*h, mode);
  return *h;
}

template <class T>
const Mat<T>& Sequential<T>::backward(const Mat<T>& gy) {
  if (last_infer_) throw std::logic_error("backward after a Mode::Infer forward (use Mode::Eval when gradients are needed)");
  const Mat<T>* g = &gy;
  for (size_t i = children_.size(); i-- > 0;) g = &children_[i]->backward(*g);
  return *g;
}

template <class T>
void Sequential<T>::plan_fusion() {
  planned_ = true;
  for (size_t i = 0; i < children_.size(); ++i) {
    Fused f;
    f.linear = dynamic_cast<Linear<T>*>(children_[i].get());
    if (!f.linear) continue;
    size_t j = i + 1;
    if (j < children_.size() && (f.bn = dynamic_cast<const BatchNorm1d<T>*>(children_[j].get()))) ++j;
    if (j < children_.size() && (f.act = dynamic_cast<const Activation<T>*>(children_[j].get()))) ++j;
    while (j < children_.size() && dynamic_cast<const Dropout<T>*>(children_[j].get())) ++j;  // identity here
    if (!f.bn && !f.act) continue;
    f.first = i;
    f.next = j;
    fused_.push_back(f);
    i = j - 1;
  }
}

template <class T>
const Mat<T>& Sequential<T>::forward_infer(const Mat<T>& x) {
  if (!planned_) plan_fusion();
  const Mat<T>* h = &x;
  size_t k = 0;
  for (size_t i = 0; i < children_.size();) {
    if (k < fused_.size() && fused_[k].first == i) {
      h = &fused_[k].linear->forward_infer(*h, fused_[k].bn, fused_[k].act);
      i = fused_[k++].next;
    } else {
      h = &children_[i++]->forward(*h, Mode::Infer);
    }
  }
  return *h;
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

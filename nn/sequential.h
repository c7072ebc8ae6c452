// nn/sequential.h — containers.
//
// Sequential: y = f_n(...f_1(x)); children are named "0", "1", ... unless given a name, and
// their parameters appear as "<child>.<param>" (PyTorch nn.Sequential naming).
// Residual:   y = x + body(x); body must map features to the same features. Its parameters
// appear under the body's own names ("blocks.0.<child>.weight").
#pragma once

#include <string>
#include <vector>

#include "nn/activation.h"
#include "nn/batchnorm.h"
#include "nn/linear.h"
#include "nn/module.h"

namespace stickbot::nn {

template <class T>
class Sequential : public Module<T> {
 public:
  Sequential() = default;
  Sequential& add(ModulePtr<T> m, std::string name = "");

  const Mat<T>& forward(const Mat<T>& x, Mode mode) override;
  const Mat<T>& backward(const Mat<T>& gy) override;
  void collect(Collector<T>& c, const std::string& prefix) override;
  Index in_features() const override;
  Index out_features() const override;
  nlohmann::json config() const override;
  void set_steps(Index steps) override;
  Index out_steps(Index in_steps) const override;
  void set_needs_input_grad(bool needed) override;
  const Mat<T>& step(const Mat<T>& x_t) override;
  void reset_state() override;
  bool couples_batch() const override;
  void set_column_offset(Index c) override { for (auto& ch : children_) ch->set_column_offset(c); }

  size_t size() const { return children_.size(); }
  Module<T>& child(size_t i) { return *children_[i]; }
  const std::string& child_name(size_t i) const { return names_[i]; }

 private:
  // Mode::Infer: runs of Linear [+ BatchNorm1d] [+ activation] [+ Dropout] done as one fused
  // Linear::forward_infer; found once, on the first Infer forward.
  struct Fused {
    size_t first = 0, next = 0;  // children [first, next)
    Linear<T>* linear = nullptr;
    const BatchNorm1d<T>* bn = nullptr;
    const Activation<T>* act = nullptr;
  };
  void plan_fusion();
  const Mat<T>& forward_infer(const Mat<T>& x);

  std::vector<ModulePtr<T>> children_;
  std::vector<std::string> names_;
  std::vector<Fused> fused_;
  bool planned_ = false, last_infer_ = false;
};

template <class T>
class Residual : public Module<T> {
 public:
  explicit Residual(ModulePtr<T> body);

  const Mat<T>& forward(const Mat<T>& x, Mode mode) override;
  const Mat<T>& backward(const Mat<T>& gy) override;
  void collect(Collector<T>& c, const std::string& prefix) override;
  Index in_features() const override { return body_->in_features(); }
  Index out_features() const override { return body_->out_features(); }
  nlohmann::json config() const override;
  void set_steps(Index steps) override { body_->set_steps(steps); }
  const Mat<T>& step(const Mat<T>& x_t) override;
  void reset_state() override { body_->reset_state(); }
  bool couples_batch() const override { return body_->couples_batch(); }
  void set_column_offset(Index c) override { body_->set_column_offset(c); }
  Module<T>& body() { return *body_; }

 private:
  ModulePtr<T> body_;
  Mat<T> y_, dx_;
};

}  // namespace stickbot::nn

// nn/network.h — a module tree plus the flat buffers that hold all of its state.
//
// Contract
//   * Construction collects every parameter and buffer of the tree, allocates one flat
//     parameter buffer, one flat gradient buffer and one flat buffer of non-trainable state
//     (64-byte aligned, zero padding between tensors), points every layer into them and
//     initialises the parameters from `seed`.
//   * forward(x, mode, steps): x is in_features x (batch * steps) (nn/tensor.h). The returned
//     matrix stays valid until the next forward. backward(gy) fills grads() (overwriting) and
//     must follow a forward in Train mode for training.
//   * The first layer's input gradient is not computed unless set_needs_input_grad(true)
//     (gradient checks with respect to the input turn it on).
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "nn/module.h"

namespace stickbot::nn {

template <class T>
class FlatBuffer {
 public:
  FlatBuffer() = default;
  explicit FlatBuffer(Index n);
  T* data() { return ptr_.get(); }
  const T* data() const { return ptr_.get(); }
  Index size() const { return n_; }
  VecMap<T> vec() { return VecMap<T>(ptr_.get(), n_); }

 private:
  struct Free { void operator()(T* p) const; };
  std::unique_ptr<T, Free> ptr_;
  Index n_ = 0;
};

template <class T>
class Network {
 public:
  explicit Network(ModulePtr<T> root, uint64_t seed = 0);
  // Builds the tree from an architecture (nn/builder.h).
  explicit Network(const nlohmann::json& architecture, uint64_t seed = 0);
  Network(const Network&) = delete;
  Network& operator=(const Network&) = delete;

  const Mat<T>& forward(const Mat<T>& x, Mode mode, Index steps = 1);
  const Mat<T>& backward(const Mat<T>& grad_out);

  // Re-draws every parameter from `seed` and resets buffers (running stats) to their defaults.
  void reset(uint64_t seed);

  Index in_features() const { return root_->in_features(); }
  Index out_features() const { return root_->out_features(); }
  nlohmann::json architecture() const;
  Module<T>& root() { return *root_; }

  // Flat buffers; their length includes alignment padding (always zero).
  T* params() { return params_.data(); }
  T* grads() { return grads_.data(); }
  T* buffers() { return buffers_.data(); }
  Index flat_size() const { return params_.size(); }
  Index num_params() const { return num_params_; }  // without padding

  const std::vector<Param<T>*>& param_list() const { return param_list_; }
  const std::vector<Buffer<T>*>& buffer_list() const { return buffer_list_; }
  Param<T>* find_param(const std::string& name) const;
  Buffer<T>* find_buffer(const std::string& name) const;

  void set_needs_input_grad(bool needed) { root_->set_needs_input_grad(needed); }
  // Call after writing parameters directly (the optimizer, loading and reset do it): layers may
  // cache values derived from weights between Eval passes.
  void touch_params() { ++param_version_; }
  // Train-mode forward passes so far; random layers (dropout) key their draws on it.
  uint64_t random_step() const { return random_step_; }
  void set_random_step(uint64_t s) { random_step_ = s; }
  uint64_t seed() const { return seed_; }

 private:
  void bind();
  ModulePtr<T> root_;
  uint64_t seed_;
  std::vector<Param<T>*> param_list_;
  std::vector<Buffer<T>*> buffer_list_;
  FlatBuffer<T> params_, grads_, buffers_;
  Index num_params_ = 0;
  Index steps_ = -1;
  uint64_t random_step_ = 0;  // incremented after each Train-mode forward
  uint64_t param_version_ = 0;
};

}  // namespace stickbot::nn

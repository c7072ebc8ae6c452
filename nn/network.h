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
//   * Threads. Big networks run each layer's GEMM on all threads. Small networks (see
//     Parallel::Auto) instead run data-parallel: per-thread replicas of the layer tree share
//     the parameters and own their workspaces; Eval batches are cut into cache-sized chunks
//     of chunk_samples() samples spread over the threads (one GEMM per layer per chunk), and a
//     Train batch is split into one slice per thread whose gradients are summed in a fixed
//     order. Data-parallel training needs a network without batch coupling (no BatchNorm);
//     dropout masks then depend on the thread count (results stay reproducible for a given
//     seed and thread count).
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

enum class Parallel { Auto, LayerGemm, DataParallel };

template <class T>
class Network {
 public:
  explicit Network(ModulePtr<T> root, uint64_t seed = 0);
  // Builds the tree from an architecture (nn/builder.h).
  explicit Network(const nlohmann::json& architecture, uint64_t seed = 0);
  ~Network();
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

  void set_needs_input_grad(bool needed) { root_->set_needs_input_grad(needed); needs_input_grad_ = needed; }
  // Auto: data-parallel when the parameters are small (< 1M: they stay in each core's cache)
  // and the batch has at least two chunks per thread (Eval) or a slice per thread (Train).
  void set_parallel(Parallel p) { parallel_ = p; }
  Index chunk_samples() const { return chunk_; }
  void set_chunk_samples(Index n) { chunk_ = std::max<Index>(n, 1); }
  // Binary16 copies of the weight matrices for inference (float networks; nn/half.h): in
  // Mode::Infer a Linear layer given at most kHalfMaxColumns columns (one frame, streaming)
  // then reads half the bytes. Each weight is rounded once (relative error <= 2^-11); the maths
  // stays float. A matrix with a value beyond the half range, or not finite, keeps using float.
  // Off by default; a double network throws std::logic_error.
  void set_half_weights(bool on);
  bool half_weights() const { return half_.size() > 0; }
  // Reads one byte of every cache line of the weights an Infer pass reads (the binary16 copy of
  // a matrix when half weights are on, else its float values; biases and buffers), so that a
  // real-time loop idling between frames can bring them back into cache before the next frame
  // instead of during it. No allocation; the values are unchanged.
  void prefetch_weights() const;
  // Call after writing parameters directly (the optimizer, loading and reset do it): layers may
  // cache values derived from weights between Eval passes.
  void touch_params() { ++param_version_; }
  // Train-mode forward passes so far; random layers (dropout) key their draws on it.
  uint64_t random_step() const { return random_step_; }
  void set_random_step(uint64_t s) { random_step_ = s; }
  uint64_t seed() const { return seed_; }

 private:
  struct Replica;
  void bind();
  bool data_parallel(Mode mode, Index batch, int threads) const;
  const Mat<T>& forward_replicas(const Mat<T>& x, Mode mode, Index steps);
  const Mat<T>& backward_replicas(const Mat<T>& grad_out);
  void make_replicas(int n);

  ModulePtr<T> root_;
  uint64_t seed_;
  std::vector<Param<T>*> param_list_;
  std::vector<Buffer<T>*> buffer_list_;
  FlatBuffer<T> params_, grads_, buffers_;
  FlatBuffer<uint16_t> half_;  // binary16 weights at the parameters' offsets, when on
  Index num_params_ = 0;
  Index steps_ = -1;
  uint64_t random_step_ = 0;  // incremented after each Train-mode forward
  uint64_t param_version_ = 0;
  bool needs_input_grad_ = false;
  Parallel parallel_ = Parallel::Auto;
  Index chunk_ = 256;
  std::vector<std::unique_ptr<Replica>> replicas_;
  bool last_forward_replicated_ = false;
  Index last_steps_ = 1, last_out_steps_ = 1;
  Mat<T> out_, dx_;
};

}  // namespace stickbot::nn

// nn/param.h — named parameters and buffers living in the network's flat buffers.
//
// Contract
//   * A layer owns Param/Buffer descriptors (shape, initialiser) but not their memory. The
//     Network collects every descriptor once, allocates ONE flat parameter buffer, ONE flat
//     gradient buffer and ONE flat buffer for non-trainable state (BatchNorm running stats),
//     and points each descriptor into them. Optimizers, clipping, serialization and gradient
//     checks are then one loop over a flat array.
//   * Names follow PyTorch's state_dict: "blocks.0.linear1.weight".
//   * Storage is column-major (rows x cols). In files a matrix is written as a row-major
//     (rows x cols) dataset, i.e. PyTorch's (out x in) Linear weight layout.
//   * Each tensor starts on a 64-byte boundary (the flat buffers pad between tensors).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "nn/tensor.h"

namespace stickbot::nn {

enum class Init {
  Zeros,
  Ones,
  TorchDefault,   // PyTorch nn.Linear default: U(-1/sqrt(fan_in), 1/sqrt(fan_in)), weights and bias
  KaimingNormal,  // N(0, 2/fan_in)        (He et al.; Martinez et al. 2017)
  KaimingUniform, // U(-sqrt(6/fan_in), +)
  XavierNormal,   // N(0, 2/(fan_in+fan_out))
  XavierUniform,  // U(-sqrt(6/(fan_in+fan_out)), +)
};

template <class T>
struct Param {
  std::string name;     // full dotted name, filled in by the Network
  Index rows = 0;       // storage shape; a vector has cols == 1
  Index cols = 1;
  bool matrix = false;  // a weight matrix (max-norm applies; written as rows x cols in files)
  Init init = Init::Zeros;
  Index fan_in = 1, fan_out = 1;
  T* value = nullptr;   // into Network's flat parameter buffer
  T* grad = nullptr;    // into Network's flat gradient buffer
  Index offset = 0;     // element offset in the flat buffers
  // A binary16 copy of a matrix for memory-bound inference (float networks with
  // Network::set_half_weights on; nn/half.h); the layer refreshes it when the weights change.
  uint16_t* half = nullptr;

  Index size() const { return rows * cols; }
  MatMap<T> W() const { return MatMap<T>(value, rows, cols); }
  MatMap<T> dW() const { return MatMap<T>(grad, rows, cols); }
  VecMap<T> v() const { return VecMap<T>(value, rows * cols); }
  VecMap<T> dv() const { return VecMap<T>(grad, rows * cols); }
};

// Non-trainable state saved with the model (BatchNorm running_mean, running_var,
// num_batches_tracked). `integer` tensors are written as int64 in files, as PyTorch does.
template <class T>
struct Buffer {
  std::string name;
  Index size = 0;
  bool integer = false;
  T fill = T(0);        // initial value
  T* value = nullptr;
  Index offset = 0;

  VecMap<T> v() const { return VecMap<T>(value, size); }
};

// Handed to Module::collect(); gathers descriptors under dotted names.
template <class T>
class Collector {
 public:
  Collector(uint64_t seed, const uint64_t* random_step, const uint64_t* param_version)
      : seed_(seed), random_step_(random_step), param_version_(param_version) {}

  void param(const std::string& full_name, Param<T>& p) {
    p.name = full_name;
    params_.push_back(&p);
  }
  void buffer(const std::string& full_name, Buffer<T>& b) {
    b.name = full_name;
    buffers_.push_back(&b);
  }
  // A seed for a module's random stream that depends only on the network seed and the
  // module's name, so adding a layer elsewhere does not change this layer's dropout masks.
  uint64_t stream_seed(const std::string& full_name) const;
  // The network's count of Train-mode forward passes: random layers key their draws on it, so
  // a gradient check can replay a pass (Network::set_random_step) and a resumed run continues
  // the same random sequence.
  const uint64_t* random_step() const { return random_step_; }
  // Changes whenever the parameters may have changed (Network::touch_params): layers may cache
  // values derived from their weights in Eval mode while it stays the same.
  const uint64_t* param_version() const { return param_version_; }

  const std::vector<Param<T>*>& params() const { return params_; }
  const std::vector<Buffer<T>*>& buffers() const { return buffers_; }

 private:
  uint64_t seed_;
  const uint64_t* random_step_;
  const uint64_t* param_version_;
  std::vector<Param<T>*> params_;
  std::vector<Buffer<T>*> buffers_;
};

}  // namespace stickbot::nn

// nn/module.h — the one interface every layer and container implements.
//
// Contract
//   forward(x, mode)  x: in_features() x N (see nn/tensor.h). Returns the output,
//                     out_features() x N', owned by the module (or x itself for identities) and
//                     valid until the next forward. The module keeps a pointer to x for
//                     backward, so x must stay alive and unchanged until then.
//   backward(gy)      gy = dL/dy for the last forward's output (same shape). WRITES (does not
//                     accumulate) dL/dparams of this module into the network's gradient buffer
//                     and returns dL/dx, valid until the next backward. Must follow a forward.
//   collect(c, pre)   registers parameters and buffers under the dotted prefix `pre`.
//   config()          the architecture as JSON; nn/builder.h rebuilds the module from it.
//   step(x_t)         streaming inference, one time step: x_t is in_features x B (one column
//                     per stream). Recurrent layers carry their state across calls until
//                     reset_state(); feed-forward layers are the Eval forward. After one call of
//                     a given B, step does not allocate.
// Workspaces are sized on the first batch of a given size and reused: after that, forward and
// backward do not allocate on the heap.
#pragma once

#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "nn/param.h"
#include "nn/tensor.h"

namespace stickbot::nn {

template <class T>
class Module {
 public:
  virtual ~Module() = default;

  virtual const Mat<T>& forward(const Mat<T>& x, Mode mode) = 0;
  virtual const Mat<T>& backward(const Mat<T>& grad_out) = 0;

  virtual void collect(Collector<T>& c, const std::string& prefix) {}
  virtual Index in_features() const = 0;
  virtual Index out_features() const = 0;
  virtual nlohmann::json config() const = 0;

  // Sequence length of the columns (see nn/tensor.h); only recurrent layers use it, containers
  // pass it on. out_steps() tells what a layer leaves (many-to-one layers return 1).
  virtual void set_steps(Index steps) {}
  virtual Index out_steps(Index in_steps) const { return in_steps; }

  virtual const Mat<T>& step(const Mat<T>& x_t) { return forward(x_t, Mode::Eval); }
  virtual void reset_state() {}

  // True when a Train-mode output column depends on other columns of the batch (BatchNorm):
  // such networks cannot train data-parallel on slices of the batch.
  virtual bool couples_batch() const { return false; }

  // The index of this forward's first column in the whole batch, for layers that draw per
  // element (dropout): a per-thread replica working on a slice draws what the whole batch
  // would, so results do not depend on the thread count. Containers pass it on.
  virtual void set_column_offset(Index first_column) { column_offset_ = first_column; }

  // The first layer's input gradient is never used; skipping it saves a GEMM per step.
  virtual void set_needs_input_grad(bool needed) { needs_input_grad_ = needed; }

 protected:
  bool needs_input_grad_ = true;
  Index column_offset_ = 0;
};

template <class T>
using ModulePtr = std::unique_ptr<Module<T>>;

}  // namespace stickbot::nn

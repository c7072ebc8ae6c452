// nn/dropout.h — inverted dropout, PyTorch semantics.
//
// Train: y = x * m / (1 - p) with m ~ Bernoulli(1 - p) per element; Eval: y = x (no copy).
// Masks come from a counter-based generator keyed by (network seed, layer name, the network's
// Train-pass counter, element index): the same seed gives the same masks for any thread count,
// and replaying a pass (Network::set_random_step) replays its masks.
#pragma once

#include "nn/module.h"

namespace stickbot::nn {

// Fills `mask` (already shaped) with 0 or 1/(1-p), keeping each element with probability 1-p.
// Element i draws value first_element + i of the counter-based stream `call_seed`, so a slice
// of a batch (first_element = its offset) gets exactly the slice of the whole batch's mask.
// Shared by Dropout and the recurrent layers.
template <class T>
void dropout_mask(Mat<T>& mask, double p, uint64_t call_seed, Index first_element = 0);

template <class T>
class Dropout : public Module<T> {
 public:
  Dropout(Index features, double p);

  const Mat<T>& forward(const Mat<T>& x, Mode mode) override;
  const Mat<T>& backward(const Mat<T>& gy) override;
  void collect(Collector<T>& c, const std::string& prefix) override;
  Index in_features() const override { return n_; }
  Index out_features() const override { return n_; }
  nlohmann::json config() const override;

  double p() const { return p_; }

 private:
  Index n_;
  double p_;
  uint64_t seed_ = 0;
  const uint64_t* random_step_ = nullptr;
  bool active_ = false;
  Mat<T> mask_, y_, dx_;  // mask_ holds 0 or 1/(1-p)
};

}  // namespace stickbot::nn

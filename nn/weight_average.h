// nn/weight_average.h — an exponential moving average of a network's parameters (Polyak
// averaging; PyTorch: torch.optim.swa_utils.AveragedModel with get_ema_multi_avg_fn). The
// averaged weights smooth out the last steps' noise, often validate better than the live ones,
// and cost nothing at inference: they are the model that gets saved.
//
// Contract
//   WeightAverage(net, decay): 0 < decay < 1; the average starts as the current parameters.
//   update(net) after each optimizer step t = 1, 2, ...:
//       avg = d avg + (1 - d) params,   d = min(decay, (1 + t) / (10 + t))
//   (TensorFlow's ExponentialMovingAverage warm-up, so the first averages do not lean on the
//   initial weights). swap(net) exchanges the averaged and the live parameters in place (swap
//   again to go back) and touches the network. Buffers (BatchNorm running statistics) are not
//   averaged. values() / updates() / restore() carry the state through a checkpoint. No
//   allocation after construction; one loop over the flat parameter buffer.
#pragma once

#include <cstdint>

#include "nn/network.h"

namespace stickbot::nn {

template <class T>
class WeightAverage {
 public:
  WeightAverage(Network<T>& net, double decay);
  void update(Network<T>& net);
  void swap(Network<T>& net);
  Vec<T>& values() { return avg_; }  // flat_size() values, the network's layout
  int64_t updates() const { return t_; }
  void restore(const Vec<T>& values, int64_t updates);  // throws std::invalid_argument on a size mismatch
  double decay() const { return decay_; }

 private:
  double decay_;
  Vec<T> avg_;
  int64_t t_ = 0;
};

}  // namespace stickbot::nn

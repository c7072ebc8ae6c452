// nn/trainer.h — one training step and an in-memory fit loop, the pieces every training run
// repeats: forward, loss, backward, clip, optimizer step, max-norm, schedule.
//
//   Trainer::step(x, y)  one minibatch (x: in x B*steps, y: out x B); returns the loss.
//                        = forward(x) then learn(y): a caller whose targets depend on the
//                        prediction (train/samples.h supervise_straight_totals) calls the two.
//                        With ema_decay, each step also updates the weight average.
//   Trainer::evaluate    loss over a whole set in Eval mode, in batches.
//   fit(...)             epochs over shuffled minibatches (seeded), validation after each
//                        epoch, early stopping, a callback per epoch; for data that fits in
//                        memory. Gathering a minibatch copies columns into preallocated
//                        buffers: no allocation per step.
// A non-finite loss throws NonFiniteLoss (the caller keeps its best checkpoint).
#pragma once

#include <functional>
#include <memory>
#include <stdexcept>
#include <vector>

#include "nn/early_stopping.h"
#include "nn/loss.h"
#include "nn/network.h"
#include "nn/optim.h"
#include "nn/schedule.h"
#include "nn/weight_average.h"

namespace stickbot::nn {

class NonFiniteLoss : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TrainConfig {
  OptimConfig optim;
  Schedule schedule;           // schedule.lr is taken from optim.lr
  double clip_grad_norm = 0;   // 0 = off
  double max_norm = 0;         // 0 = off; per weight matrix (Martinez: 1)
  bool max_norm_per_row = false;
  double ema_decay = 0;        // 0 = off; else the weight average's decay (nn/weight_average.h)
};

template <class T>
class Trainer {
 public:
  Trainer(Network<T>& net, std::unique_ptr<Loss<T>> loss, const TrainConfig& cfg);

  T step(const Mat<T>& x, const Mat<T>& y, Index steps = 1, const Mat<T>* weights = nullptr);  // nn/loss.h
  // The two halves of step: the Train-mode forward (its prediction), then loss, backward and
  // update against y for that forward.
  const Mat<T>& forward(const Mat<T>& x, Index steps = 1);
  T learn(const Mat<T>& y, const Mat<T>* weights = nullptr);
  // Mean loss over all samples of (x, y), in batches of `batch` samples, Eval mode. y has one
  // column per sample or one per step.
  double evaluate(const Mat<T>& x, const Mat<T>& y, Index batch, Index steps = 1);

  Network<T>& net() { return net_; }
  Optimizer<T>& optimizer() { return opt_; }
  Loss<T>& loss() { return *loss_; }
  long long steps_done() const { return opt_.steps(); }
  double current_lr() const { return cfg_.schedule.at(opt_.steps()); }
  double last_grad_norm() const { return last_grad_norm_; }
  // The moving average of the weights (TrainConfig::ema_decay > 0), updated after every step;
  // null when off. fit() validates with the averaged weights swapped in.
  WeightAverage<T>* average() { return avg_.get(); }

 private:
  Network<T>& net_;
  std::unique_ptr<Loss<T>> loss_;
  TrainConfig cfg_;
  Optimizer<T> opt_;
  double last_grad_norm_ = 0;
  std::unique_ptr<WeightAverage<T>> avg_;
  Mat<T> xb_, yb_;
  const Mat<T>* pred_ = nullptr;  // forward's output, until learn uses it
};

struct EpochReport {
  int epoch;            // from 1
  long long step;
  double train_loss;    // mean over the epoch's minibatches
  double val_loss;      // NaN without validation data
  double samples_per_s; // training throughput of this epoch
  double seconds;       // wall time since fit() started
  bool best;            // val_loss (or train_loss without validation) improved
};

struct FitConfig {
  Index batch = 64;
  int epochs = 10;
  double max_seconds = 0;  // stop after this much training time (0 = no limit)
  int patience = 0;        // early stopping on val_loss (0 = off)
  uint64_t shuffle_seed = 0;
  bool drop_last = true;   // skip a last partial minibatch (BatchNorm needs >= 2 samples)
};

// Returns false from the callback to stop. Columns of x are samples (steps = 1) or sequences
// of `steps` columns each; y has one column per sample (many-to-one) or one per step.
template <class T>
std::vector<EpochReport> fit(Trainer<T>& trainer, const Mat<T>& x, const Mat<T>& y, const Mat<T>* x_val,
                             const Mat<T>* y_val, const FitConfig& cfg,
                             const std::function<bool(const EpochReport&)>& on_epoch = {}, Index steps = 1);

}  // namespace stickbot::nn

// nn/early_stopping.h — stop when a validation metric has not improved for `patience` checks.
//
// update(value) returns true when this value is the new best (save a checkpoint then).
// should_stop() is true after `patience` consecutive updates without an improvement of more
// than min_delta. Mode::Min for losses and errors, Mode::Max for scores such as R2.
// NaN never counts as an improvement.
#pragma once

#include <cmath>
#include <limits>

namespace stickbot::nn {

class EarlyStopping {
 public:
  enum class Goal { Min, Max };
  explicit EarlyStopping(int patience = 10, double min_delta = 0.0, Goal goal = Goal::Min)
      : patience_(patience), min_delta_(min_delta), goal_(goal) {}

  bool update(double value) {
    const bool better = !std::isnan(value) &&
                        (goal_ == Goal::Min ? value < best_ - min_delta_ : value > best_ + min_delta_);
    if (!seen_ && !std::isnan(value)) {  // the first finite value is always the best so far
      seen_ = true; best_ = value; bad_ = 0; return true;
    }
    if (better) { best_ = value; bad_ = 0; return true; }
    ++bad_;
    return false;
  }
  bool should_stop() const { return bad_ >= patience_; }
  double best() const { return best_; }
  int epochs_without_improvement() const { return bad_; }
  // For resuming a run.
  void restore(double best, int bad) { best_ = best; bad_ = bad; seen_ = !std::isnan(best); }

 private:
  int patience_;
  double min_delta_;
  Goal goal_;
  bool seen_ = false;
  double best_ = std::numeric_limits<double>::quiet_NaN();
  int bad_ = 0;
};

}  // namespace stickbot::nn

// infer/runtime/one_euro.h — the One-Euro filter (Casiez, Roussel, Vogel, CHI 2012) for one
// scalar channel: a first-order low-pass whose cutoff rises with the signal's speed, so slow
// motion is smoothed hard and fast motion lags little. Fixed time step; no allocation.
#pragma once

#include <cmath>

namespace stickbot::infer {

class OneEuro {
 public:
  OneEuro() = default;
  OneEuro(double min_cutoff, double beta, double d_cutoff, double dt)
      : min_cutoff_(min_cutoff), beta_(beta), d_cutoff_(d_cutoff), dt_(dt) {}

  void reset(double x) {
    x_ = x;
    dx_ = 0;
    ready_ = true;
  }
  bool ready() const { return ready_; }
  double value() const { return x_; }

  double filter(double x) {
    if (!ready_) {
      reset(x);
      return x;
    }
    const double dx = (x - x_) / dt_;
    dx_ += alpha(d_cutoff_) * (dx - dx_);
    const double cutoff = min_cutoff_ + beta_ * std::abs(dx_);
    x_ += alpha(cutoff) * (x - x_);
    return x_;
  }

 private:
  double min_cutoff_ = 1, beta_ = 0, d_cutoff_ = 1, dt_ = 1.0 / 30;
  double x_ = 0, dx_ = 0;
  bool ready_ = false;
  double alpha(double cutoff) const {
    const double tau = 1.0 / (2 * M_PI * cutoff);
    return 1.0 / (1.0 + tau / dt_);
  }
};

}  // namespace stickbot::infer

// infer/runtime/keypoint_tracker.h — per-point smoothing, hold/extrapolation and outlier gating
// between the stream and the retargeter (keypoints in world metres; twist angles in radians).
//
// Contract (per point, once per frame in update()):
//   * A valid measurement is filtered (FilterSettings: Kalman, One-Euro, or none = taken as is)
//     and resets the point's age to 0. Unless the filter is off, one farther from the current
//     estimate than gate_speed x elapsed time counts as missing (gated) — except once the point is
//     lost, when the next measurement is taken as a fresh start (the filter restarts there).
//   * A missing point ages by one frame: for up to hold_frames frames the Kalman filter
//     extrapolates it at constant velocity (the others hold it), after that it is lost and its
//     value stays where it was (the runtime freezes the limbs it drives).
//   * angles = true: measurements are unwrapped against the estimate (a twist crossing pi does
//     not jump); outputs are continuous angles.
//   Before its first measurement a point is NaN and lost. reset() forgets every point (after
//   input silence). No allocation after construction.
#pragma once

#include <cstdint>
#include <vector>

#include "infer/runtime/filter_settings.h"
#include "infer/runtime/kalman_point.h"
#include "infer/runtime/one_euro.h"

namespace stickbot::infer {

class PointTracker {
 public:
  PointTracker(int points, int dims, double dt, const FilterSettings& settings, int hold_frames, bool angles = false);

  // z, out: points x dims; valid: per point. Returns how many valid measurements were gated.
  int update(const double* z, const uint8_t* valid, double* out);
  void reset();

  int points() const { return n_; }
  int age(int p) const { return age_[size_t(p)]; }
  bool lost(int p) const { return age_[size_t(p)] > hold_; }
  static constexpr int kNever = 1 << 30;

 private:
  int n_, dims_, hold_;
  double dt_;
  bool angles_;
  FilterSettings s_;
  std::vector<KalmanPoint> kalman_;
  std::vector<OneEuro> euro_;
  std::vector<double> est_, scratch_;
  std::vector<int> age_;

  void start(int p, const double* z);
  void measure(int p, const double* z);
  void extrapolate(int p);
};

}  // namespace stickbot::infer

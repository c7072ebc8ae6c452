#include "infer/runtime/keypoint_tracker.h"

#include <cmath>

namespace stickbot::infer {

namespace {

double wrap(double a) { return std::remainder(a, 2 * M_PI); }

}  // namespace

PointTracker::PointTracker(int points, int dims, double dt, const FilterSettings& s, int hold_frames, bool angles)
    : n_(points), dims_(dims), hold_(hold_frames), dt_(dt), angles_(angles), s_(s) {
  if (s.kind == FilterKind::Kalman)
    for (int p = 0; p < points; ++p) kalman_.emplace_back(dims, dt, s.kalman_acceleration, s.kalman_measurement);
  if (s.kind == FilterKind::OneEuro)
    euro_.assign(size_t(points) * dims, OneEuro(s.one_euro_min_cutoff, s.one_euro_beta, s.one_euro_d_cutoff, dt));
  est_.assign(size_t(points) * dims, NAN);
  scratch_.assign(size_t(dims), 0.0);
  age_.assign(size_t(points), kNever);
}

void PointTracker::reset() {
  for (double& e : est_) e = NAN;
  for (int& a : age_) a = kNever;
}

void PointTracker::start(int p, const double* z) {
  double* e = &est_[size_t(p) * dims_];
  for (int d = 0; d < dims_; ++d) e[d] = z[d];
  if (s_.kind == FilterKind::Kalman) kalman_[size_t(p)].reset(z);
  if (s_.kind == FilterKind::OneEuro)
    for (int d = 0; d < dims_; ++d) euro_[size_t(p) * dims_ + d].reset(z[d]);
}

void PointTracker::measure(int p, const double* z) {
  double* e = &est_[size_t(p) * dims_];
  switch (s_.kind) {
    case FilterKind::None:
      for (int d = 0; d < dims_; ++d) e[d] = z[d];
      break;
    case FilterKind::Kalman: {
      KalmanPoint& k = kalman_[size_t(p)];
      k.correct(z);
      for (int d = 0; d < dims_; ++d) e[d] = k.position(d);
      break;
    }
    case FilterKind::OneEuro:
      for (int d = 0; d < dims_; ++d) e[d] = euro_[size_t(p) * dims_ + d].filter(z[d]);
      break;
  }
}

void PointTracker::extrapolate(int p) {
  if (s_.kind != FilterKind::Kalman) return;  // hold
  double* e = &est_[size_t(p) * dims_];
  for (int d = 0; d < dims_; ++d) e[d] = kalman_[size_t(p)].position(d);
}

int PointTracker::update(const double* z, const uint8_t* valid, double* out) {
  int gated = 0;
  for (int p = 0; p < n_; ++p) {
    const double* zp = z + size_t(p) * dims_;
    double* e = &est_[size_t(p) * dims_];
    const bool tracking = age_[size_t(p)] <= hold_;
    // the motion model's step first: the gate and the update compare against the prediction
    if (tracking && s_.kind == FilterKind::Kalman) {
      kalman_[size_t(p)].predict();
      extrapolate(p);
    }
    bool take = valid[p] != 0;
    if (take && angles_ && tracking) {  // unwrap against the estimate
      for (int d = 0; d < dims_; ++d) scratch_[size_t(d)] = e[d] + wrap(zp[d] - e[d]);
      zp = scratch_.data();
    }
    if (take && tracking && s_.kind != FilterKind::None && s_.gate_speed > 0) {
      double d2 = 0;
      for (int d = 0; d < dims_; ++d) d2 += (zp[d] - e[d]) * (zp[d] - e[d]);
      const double reach = s_.gate_speed * dt_ * (age_[size_t(p)] + 1);
      if (d2 > reach * reach) {
        take = false;
        ++gated;
      }
    }
    if (take) {
      if (tracking) measure(p, zp);
      else start(p, zp);
      age_[size_t(p)] = 0;
    } else if (age_[size_t(p)] < kNever) {
      ++age_[size_t(p)];  // once past hold_frames: lost, it stays where the last step left it
    }
    for (int d = 0; d < dims_; ++d) out[size_t(p) * dims_ + d] = e[d];
  }
  return gated;
}

}  // namespace stickbot::infer

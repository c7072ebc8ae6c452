#include "infer/runtime/kalman_point.h"

#include <stdexcept>
#include <string>

namespace stickbot::infer {

KalmanPoint::KalmanPoint(int dims, double dt, double acceleration, double measurement)
    : dims_(dims), dt_(dt), r_(measurement * measurement) {
  if (dims < 1 || dims > kMaxDims) throw std::invalid_argument("KalmanPoint: dims " + std::to_string(dims) + ", expected 1..3");
  const double q = acceleration * acceleration;
  q00_ = q * dt * dt * dt * dt / 4;
  q01_ = q * dt * dt * dt / 2;
  q11_ = q * dt * dt;
}

void KalmanPoint::reset(const double* z) {
  for (int d = 0; d < dims_; ++d) {
    pos_[d] = z[d];
    vel_[d] = 0;
  }
  p00_ = r_;
  p01_ = 0;
  p11_ = 1.0;
}

// x = F x;  P = F P F^T + Q  with F = [1 dt; 0 1]
void KalmanPoint::predict() {
  for (int d = 0; d < dims_; ++d) pos_[d] += dt_ * vel_[d];
  p00_ += dt_ * (2 * p01_ + dt_ * p11_) + q00_;
  p01_ += dt_ * p11_ + q01_;
  p11_ += q11_;
}

// K = P H^T / (H P H^T + R);  x += K (z - H x);  P -= K H P  with H = [1 0]
void KalmanPoint::correct(const double* z) {
  const double s = p00_ + r_, k0 = p00_ / s, k1 = p01_ / s;
  for (int d = 0; d < dims_; ++d) {
    const double e = z[d] - pos_[d];
    pos_[d] += k0 * e;
    vel_[d] += k1 * e;
  }
  p11_ -= k1 * p01_;
  p01_ -= k0 * p01_;
  p00_ -= k0 * p00_;
}

}  // namespace stickbot::infer

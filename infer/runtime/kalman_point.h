// infer/runtime/kalman_point.h — a constant-velocity Kalman filter for one point of `dims`
// coordinates (1..3: 3 for a keypoint, 1 for a twist angle).
//
// State [position, velocity] per coordinate, fixed time step dt. Process noise: white
// acceleration of standard deviation `acceleration` (Q = sigma_a^2 [dt^4/4, dt^3/2; dt^3/2, dt^2]
// per coordinate); measurement noise standard deviation `measurement` (R = sigma_m^2 I).
// reset(z) starts at z with zero velocity, position variance sigma_m^2 and velocity variance
// 1 (unit/s)^2. predict() extrapolates one step (also the step for a missing measurement);
// correct(z) folds one in. Units are the caller's (metres or radians, seconds).
//
// Why not cv::KalmanFilter: this is the filter OpenCV's would run with the 2*dims-state model
// above, but F, Q, H, R and the initial covariance are block-diagonal with the same 2x2 block for
// every coordinate, so the covariance stays one shared 2x2 matrix and the gain one pair of
// numbers: the whole update is a dozen multiply-adds. OpenCV's general matrices cost ~2.7 us per
// point per frame here (130 us for 24 keypoints, an eighth of the real-time budget).
// tests/infer/test_runtime_filters.cpp checks this against cv::KalmanFilter step by step.
#pragma once

namespace stickbot::infer {

class KalmanPoint {
 public:
  static constexpr int kMaxDims = 3;

  KalmanPoint(int dims, double dt, double acceleration, double measurement);
  void reset(const double* z);
  void predict();
  void correct(const double* z);
  double position(int d) const { return pos_[d]; }
  double velocity(int d) const { return vel_[d]; }

 private:
  int dims_;
  double dt_, q00_, q01_, q11_, r_;
  double pos_[kMaxDims] = {}, vel_[kMaxDims] = {};
  double p00_ = 0, p01_ = 0, p11_ = 0;  // the shared covariance [position, velocity]
};

}  // namespace stickbot::infer

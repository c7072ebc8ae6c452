// infer/runtime/kalman_point.h — a constant-velocity Kalman filter for one point of `dims`
// coordinates (3 for a keypoint, 1 for a twist angle), on OpenCV's cv::KalmanFilter.
//
// State [position, velocity] (2 x dims), fixed time step dt. Process noise: white acceleration
// of standard deviation `acceleration` (Q = sigma_a^2 [dt^4/4, dt^3/2; dt^3/2, dt^2] per
// coordinate); measurement noise standard deviation `measurement`. reset(z) starts at z with
// zero velocity and a velocity uncertainty of 1 unit/s. predict() extrapolates one step (a
// missing measurement); correct(z) folds one in. OpenCV sizes every matrix at construction;
// cv::KalmanFilter reuses its members afterwards (tests/infer/test_runtime_filters.cpp counts).
#pragma once

#include <opencv2/video/tracking.hpp>

namespace stickbot::infer {

class KalmanPoint {
 public:
  KalmanPoint(int dims, double dt, double acceleration, double measurement);
  void reset(const double* z);
  void predict();
  void correct(const double* z);
  double position(int d) const { return kf_.statePost.at<double>(d); }
  double velocity(int d) const { return kf_.statePost.at<double>(dims_ + d); }

 private:
  int dims_;
  double measurement_;
  cv::KalmanFilter kf_;
  cv::Mat z_;
};

}  // namespace stickbot::infer

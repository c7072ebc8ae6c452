#include "infer/runtime/kalman_point.h"

namespace stickbot::infer {

KalmanPoint::KalmanPoint(int dims, double dt, double acceleration, double measurement)
    : dims_(dims), measurement_(measurement), kf_(2 * dims, dims, 0, CV_64F), z_(dims, 1, CV_64F) {
  const int n = 2 * dims;
  kf_.transitionMatrix = cv::Mat::eye(n, n, CV_64F);
  kf_.measurementMatrix = cv::Mat::zeros(dims, n, CV_64F);
  kf_.processNoiseCov = cv::Mat::zeros(n, n, CV_64F);
  const double q = acceleration * acceleration;
  for (int d = 0; d < dims; ++d) {
    kf_.transitionMatrix.at<double>(d, dims + d) = dt;
    kf_.measurementMatrix.at<double>(d, d) = 1;
    kf_.processNoiseCov.at<double>(d, d) = q * dt * dt * dt * dt / 4;
    kf_.processNoiseCov.at<double>(d, dims + d) = q * dt * dt * dt / 2;
    kf_.processNoiseCov.at<double>(dims + d, d) = q * dt * dt * dt / 2;
    kf_.processNoiseCov.at<double>(dims + d, dims + d) = q * dt * dt;
  }
  kf_.measurementNoiseCov = cv::Mat::eye(dims, dims, CV_64F) * (measurement * measurement);
}

void KalmanPoint::reset(const double* z) {
  kf_.statePost.setTo(0);
  kf_.errorCovPost.setTo(0);
  for (int d = 0; d < dims_; ++d) {
    kf_.statePost.at<double>(d) = z[d];
    kf_.errorCovPost.at<double>(d, d) = measurement_ * measurement_;
    kf_.errorCovPost.at<double>(dims_ + d, dims_ + d) = 1.0;
  }
}

void KalmanPoint::predict() { kf_.predict(); }

void KalmanPoint::correct(const double* z) {
  for (int d = 0; d < dims_; ++d) z_.at<double>(d) = z[d];
  kf_.correct(z_);
}

}  // namespace stickbot::infer

// Keypoint smoothing (a constant-velocity Kalman filter checked against OpenCV's, One-Euro), hold / extrapolation
// of missing points, the outlier gate, and that none of it allocates per frame.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/video/tracking.hpp>
#include <random>

#include "infer/runtime/kalman_point.h"
#include "infer/runtime/keypoint_tracker.h"
#include "infer/runtime/one_euro.h"
#include "tests/common/alloc_counter.h"

using namespace stickbot::infer;

namespace {

FilterSettings settings(FilterKind k) {
  FilterSettings s;
  s.kind = k;
  return s;
}

}  // namespace

TEST(KalmanPoint, TracksConstantVelocityAndSmoothsNoiseAsTheTheorySays) {
  // The steady-state error of a constant-velocity Kalman filter follows from the Riccati
  // recursion; the filter must reach it on a long noisy constant-velocity track.
  const double dt = 1.0 / 30, sa = 0.5, sm = 0.02;
  double p00 = sm * sm, p01 = 0, p11 = 1;
  for (int i = 0; i < 5000; ++i) {
    const double a00 = p00 + 2 * dt * p01 + dt * dt * p11 + sa * sa * std::pow(dt, 4) / 4;
    const double a01 = p01 + dt * p11 + sa * sa * std::pow(dt, 3) / 2, a11 = p11 + sa * sa * dt * dt;
    const double S = a00 + sm * sm, k0 = a00 / S, k1 = a01 / S;
    p00 = (1 - k0) * a00;
    p01 = (1 - k0) * a01;
    p11 = a11 - k1 * a01;
  }
  const double expected_pos = std::sqrt(p00), expected_vel = std::sqrt(p11);  // ~9 mm, ~0.05 m/s
  KalmanPoint k(3, dt, sa, sm);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, sm);
  const double z0[3] = {0, 0, 1};
  k.reset(z0);
  double raw = 0, filtered = 0, vel = 0;
  int n = 0;
  for (int t = 1; t <= 6000; ++t) {
    const double truth = 0.5 * t * dt;  // 0.5 m/s along x
    const double z[3] = {truth + noise(rng), noise(rng), 1 + noise(rng)};
    k.predict();
    k.correct(z);
    if (t > 300) {
      raw += std::pow(z[0] - truth, 2);
      filtered += std::pow(k.position(0) - truth, 2);
      vel += std::pow(k.velocity(0) - 0.5, 2);
      ++n;
    }
  }
  EXPECT_NEAR(std::sqrt(raw / n), sm, 0.1 * sm);
  EXPECT_NEAR(std::sqrt(filtered / n), expected_pos, 0.2 * expected_pos);
  EXPECT_LT(std::sqrt(filtered / n), 0.6 * std::sqrt(raw / n));
  // the track has no acceleration at all: the velocity is better than the filter's own bound
  EXPECT_LT(std::sqrt(vel / n), expected_vel);
  EXPECT_NEAR(k.velocity(0), 0.5, 3 * expected_vel);
}

// The reference: OpenCV's general filter with the full 2*dims-state model, as
// kalman_point.h describes it. Same states and covariances step by step, through missing
// measurements (predict only) and a restart.
TEST(KalmanPoint, EqualsOpenCvsKalmanFilterOnTheFullModel) {
  const double dt = 1.0 / 120, sa = 3.0, sm = 0.015;
  for (int dims : {1, 3}) {
    const int n = 2 * dims;
    cv::KalmanFilter cvk(n, dims, 0, CV_64F);
    cvk.transitionMatrix = cv::Mat::eye(n, n, CV_64F);
    cvk.measurementMatrix = cv::Mat::zeros(dims, n, CV_64F);
    cvk.processNoiseCov = cv::Mat::zeros(n, n, CV_64F);
    for (int d = 0; d < dims; ++d) {
      cvk.transitionMatrix.at<double>(d, dims + d) = dt;
      cvk.measurementMatrix.at<double>(d, d) = 1;
      cvk.processNoiseCov.at<double>(d, d) = sa * sa * std::pow(dt, 4) / 4;
      cvk.processNoiseCov.at<double>(d, dims + d) = cvk.processNoiseCov.at<double>(dims + d, d) = sa * sa * std::pow(dt, 3) / 2;
      cvk.processNoiseCov.at<double>(dims + d, dims + d) = sa * sa * dt * dt;
    }
    cvk.measurementNoiseCov = cv::Mat::eye(dims, dims, CV_64F) * (sm * sm);
    auto cv_reset = [&](const double* z) {
      cvk.statePost.setTo(0);
      cvk.errorCovPost.setTo(0);
      for (int d = 0; d < dims; ++d) {
        cvk.statePost.at<double>(d) = z[d];
        cvk.errorCovPost.at<double>(d, d) = sm * sm;
        cvk.errorCovPost.at<double>(dims + d, dims + d) = 1.0;
      }
    };
    KalmanPoint k(dims, dt, sa, sm);
    std::mt19937 rng(11);
    std::normal_distribution<double> noise(0, sm);
    std::uniform_real_distribution<double> u(0, 1);
    double z[3] = {0.3, -0.2, 1.1};
    k.reset(z);
    cv_reset(z);
    double worst = 0;
    for (int t = 1; t <= 3000; ++t) {
      for (int d = 0; d < dims; ++d) z[d] = std::sin(0.01 * t * (d + 1)) + noise(rng);
      if (t == 1500) {  // a lost point found again
        k.reset(z);
        cv_reset(z);
        continue;
      }
      k.predict();
      cvk.predict();
      if (u(rng) < 0.8) {  // a fifth of the frames have no measurement
        k.correct(z);
        cvk.correct(cv::Mat(dims, 1, CV_64F, z));
      }
      for (int d = 0; d < dims; ++d) {
        worst = std::max(worst, std::abs(k.position(d) - cvk.statePost.at<double>(d)));
        worst = std::max(worst, std::abs(k.velocity(d) - cvk.statePost.at<double>(dims + d)));
      }
    }
    EXPECT_LT(worst, 1e-9) << dims << " coordinates";
  }
}

TEST(OneEuro, FollowsASlowSignalSmoothlyAndAStepQuickly) {
  OneEuro f(1.0, 0.5, 1.0, 1.0 / 30);
  f.filter(0);
  for (int i = 0; i < 30; ++i) f.filter(i % 2 ? 0.01 : -0.01);  // jitter
  EXPECT_LT(std::abs(f.value()), 0.005);
  for (int i = 0; i < 15; ++i) f.filter(1.0);  // a fast move: the cutoff rises
  EXPECT_GT(f.value(), 0.9);
}

TEST(PointTracker, HoldsThenLosesAMissingPointAndRestartsCleanly) {
  for (FilterKind kind : {FilterKind::None, FilterKind::Kalman, FilterKind::OneEuro}) {
    PointTracker tr(2, 3, 1.0 / 30, settings(kind), 3);
    double z[6] = {0, 0, 1, 1, 0, 1}, out[6];
    uint8_t valid[2] = {1, 1};
    EXPECT_TRUE(tr.lost(0));  // never seen
    for (int t = 0; t < 10; ++t) {
      z[0] = 0.01 * t;
      tr.update(z, valid, out);
    }
    EXPECT_EQ(tr.age(0), 0);
    valid[0] = 0;
    for (int t = 0; t < 3; ++t) {
      tr.update(z, valid, out);
      EXPECT_FALSE(tr.lost(0)) << filter_kind_name(kind);
    }
    EXPECT_EQ(tr.age(0), 3);
    tr.update(z, valid, out);
    EXPECT_TRUE(tr.lost(0));
    const double frozen = out[0];
    tr.update(z, valid, out);
    EXPECT_DOUBLE_EQ(out[0], frozen) << "a lost point stays put";
    EXPECT_FALSE(tr.lost(1));
    // it comes back far away: a fresh start there, not a gated outlier
    valid[0] = 1;
    z[0] = 3.0;
    tr.update(z, valid, out);
    EXPECT_EQ(tr.age(0), 0);
    EXPECT_DOUBLE_EQ(out[0], 3.0) << filter_kind_name(kind);
  }
}

TEST(PointTracker, KalmanExtrapolatesAtConstantVelocity) {
  PointTracker tr(1, 3, 1.0 / 30, settings(FilterKind::Kalman), 6);
  double z[3] = {0, 0, 1}, out[3];
  uint8_t valid[1] = {1};
  for (int t = 0; t < 60; ++t) {
    z[0] = 1.0 * t / 30;  // 1 m/s
    tr.update(z, valid, out);
  }
  valid[0] = 0;
  tr.update(z, valid, out);
  tr.update(z, valid, out);
  EXPECT_NEAR(out[0], z[0] + 2.0 / 30, 0.01);
}

TEST(PointTracker, GatesATeleportButNotWithTheFilterOff) {
  double z[3] = {0, 0, 1}, out[3];
  uint8_t valid[1] = {1};
  PointTracker on(1, 3, 1.0 / 30, settings(FilterKind::Kalman), 5);
  PointTracker off(1, 3, 1.0 / 30, settings(FilterKind::None), 5);
  for (int t = 0; t < 10; ++t) on.update(z, valid, out), off.update(z, valid, out);
  z[0] = 2.0;  // 2 m in one frame = 60 m/s
  EXPECT_EQ(on.update(z, valid, out), 1);
  EXPECT_LT(std::abs(out[0]), 0.01);
  EXPECT_EQ(off.update(z, valid, out), 0);
  EXPECT_DOUBLE_EQ(out[0], 2.0);
}

TEST(PointTracker, AnglesAreUnwrapped) {
  PointTracker tr(1, 1, 1.0 / 30, settings(FilterKind::OneEuro), 5, true);
  double z = 3.1, out = 0;
  uint8_t valid = 1;
  tr.update(&z, &valid, &out);
  z = -3.1;  // 0.083 rad further on, across pi
  tr.update(&z, &valid, &out);
  EXPECT_GT(out, 3.0);
  EXPECT_LT(out, 3.2);
}

TEST(PointTracker, UpdateDoesNotAllocate) {
  for (FilterKind kind : {FilterKind::None, FilterKind::Kalman, FilterKind::OneEuro}) {
    PointTracker tr(24, 3, 1.0 / 30, settings(kind), 4);
    std::vector<double> z(72, 0.5), out(72);
    std::vector<uint8_t> valid(24, 1);
    tr.update(z.data(), valid.data(), out.data());
    if (!stickbot::test::AllocCounter::available()) GTEST_SKIP() << "allocation counting unavailable (sanitizer)";
    stickbot::test::AllocCounter counter;
    for (int t = 0; t < 50; ++t) {
      z[0] += 0.01;
      valid[size_t(t % 24)] = t % 3 != 0;
      tr.update(z.data(), valid.data(), out.data());
    }
    EXPECT_EQ(counter.count(), 0u) << filter_kind_name(kind);
  }
}

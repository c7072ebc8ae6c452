// Gap filling, Savitzky-Golay, resampling, STONES normalisation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "data/error.h"
#include "data/gap_fill.h"
#include "data/keypoint_set.h"
#include "data/normalise.h"
#include "data/resample.h"
#include "data/rotation.h"
#include "data/savgol.h"

using namespace stickbot::data;

TEST(GapFill, ShortGapsFilledLongAndEdgeGapsReported) {
  const int T = 60;
  std::vector<Eigen::Vector3d> p(T);
  for (int t = 0; t < T; ++t) p[t] = Eigen::Vector3d(0.01 * t, std::sin(0.1 * t), 2.0);
  const std::vector<Eigen::Vector3d> truth = p;
  for (int t = 10; t < 15; ++t) p[t].setConstant(NAN);  // 5 frames: filled
  for (int t = 25; t < 45; ++t) p[t].setConstant(NAN);  // 20 frames: too long
  for (int t = 0; t < 3; ++t) p[t].setConstant(NAN);    // at the start: cannot bracket
  p[50].x() = NAN;                                      // one coordinate missing = the point is missing
  std::vector<uint8_t> flags;
  const GapReport r = fill_gaps(p, T, 1, 8, &flags);
  EXPECT_EQ(r.filled_gaps, 2);
  EXPECT_EQ(r.filled_samples, 6);
  EXPECT_EQ(r.long_gaps, 1);
  EXPECT_EQ(r.long_samples, 20);
  EXPECT_EQ(r.edge_gaps, 1);
  EXPECT_EQ(r.longest_gap, 20);
  for (int t = 10; t < 15; ++t) {
    EXPECT_NEAR(p[t].x(), truth[t].x(), 1e-12);  // linear: exact
    EXPECT_NEAR(p[t].y(), truth[t].y(), 1e-3);   // smooth: cubic accuracy
    EXPECT_EQ(flags[t], kFilled);
  }
  EXPECT_FALSE(p[30].allFinite());
  EXPECT_EQ(flags[30], kMissing);
  EXPECT_FALSE(p[0].allFinite());
  EXPECT_NEAR(p[50].y(), truth[50].y(), 1e-3);
}

TEST(SavitzkyGolay, KnownWeightsPolynomialsAndNoise) {
  const std::vector<double> w = savgol_weights(5, 2);
  const double ref[5] = {-3, 12, 17, 12, -3};  // the classic 5-point quadratic smoother / 35
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(w[2 * 5 + i], ref[i] / 35, 1e-12);
  // a quadratic passes unchanged, edges included
  const int T = 40;
  std::vector<Eigen::Vector3d> p(T), q;
  for (int t = 0; t < T; ++t) p[t] = Eigen::Vector3d(0.5 * t * t - t, 3.0, -0.01 * t);
  q = p;
  savgol_points(q, T, 1, 7, 2);
  for (int t = 0; t < T; ++t) EXPECT_LT((q[t] - p[t]).norm(), 1e-9) << t;
  // white noise variance drops
  std::mt19937 rng(1);
  std::normal_distribution<double> N(0, 1);
  std::vector<Eigen::Vector3d> n(2000);
  for (auto& v : n) v = Eigen::Vector3d(N(rng), N(rng), N(rng));
  auto var = [](const std::vector<Eigen::Vector3d>& v) {
    double s = 0;
    for (const auto& x : v) s += x.squaredNorm();
    return s / v.size();
  };
  const double before = var(n);
  savgol_points(n, 2000, 1, 11, 2);
  EXPECT_LT(var(n), 0.5 * before);
  EXPECT_THROW(savgol_weights(4, 2), DataError);
  EXPECT_THROW(savgol_weights(5, 5), DataError);
}

TEST(Resample, IntegerRatiosPickFramesOthersInterpolate) {
  EXPECT_EQ(resampled_frames(301, 120, 30), 76);
  EXPECT_EQ(resampled_frames(1, 120, 30), 1);
  const int T = 301;
  std::vector<Eigen::Vector3d> p(T), q;
  for (int t = 0; t < T; ++t) p[t] = Eigen::Vector3d(std::sin(0.05 * t), 0.3 * t, 1);
  resample_points(p, T, 1, 120, 30, q);
  ASSERT_EQ(q.size(), 76u);
  for (int i = 0; i < 76; ++i) EXPECT_EQ(q[i], p[4 * i]);
  resample_points(p, T, 1, 100, 30, q);  // 3.33 input frames per output frame
  for (size_t i = 0; i < q.size(); ++i) {
    const double x = i * 100.0 / 30.0;
    EXPECT_NEAR(q[i].y(), 0.3 * x, 1e-9);                  // linear: exact with Catmull-Rom
    EXPECT_NEAR(q[i].x(), std::sin(0.05 * x), 1e-5);
  }
  // angles take the short way round
  std::vector<double> a = {179 * kDeg, -179 * kDeg}, b;
  resample_angles(a, 2, 1, 1, 2, b);
  ASSERT_EQ(b.size(), 3u);
  EXPECT_NEAR(std::abs(b[1]), kPi, 1e-12);
  // a flag on any source frame an output frame stands for survives
  std::vector<uint8_t> m(12, 0), mo;
  m[5] = 4;
  resample_mask(m, 12, 1, 4, 1, mo);
  ASSERT_EQ(mo.size(), 3u);
  EXPECT_EQ(mo[1], 4);
  EXPECT_EQ(mo[0], 0);
}

TEST(Normalise, StonesFrameIsInvariantToPlacementAndHeading) {
  KeypointSet set;
  for (const char* n : {"pelvis", "lhip", "rhip", "head", "lhand"}) set.keypoints.push_back({n, n, -1});
  set.origin = 0, set.left_hip = 1, set.right_hip = 2;
  // a body facing +Z with Y up, left = +X
  const std::vector<Eigen::Vector3d> body = {{0, 1, 0}, {0.1, 0.95, 0}, {-0.1, 0.95, 0}, {0, 1.7, 0.05}, {0.6, 1.4, 0.2}};
  std::vector<Eigen::Vector3d> a, b, moved;
  normalise_stones(body, 1, set, 1, false, a);
  EXPECT_LT((a[0]).norm(), 1e-12);
  EXPECT_NEAR(a[1].x(), 0.1, 1e-12);                      // left hip on +X
  EXPECT_NEAR(a[3].y(), 0.7, 1e-12);                      // up stays up
  EXPECT_NEAR(a[4].z(), 0.2, 1e-12);                      // forward is +Z
  const Eigen::Matrix3d R = Eigen::AngleAxisd(2.1, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (const auto& p : body) moved.push_back(R * p + Eigen::Vector3d(3, 0, -7));
  normalise_stones(moved, 1, set, 1, false, b);
  for (size_t k = 0; k < a.size(); ++k) EXPECT_LT((a[k] - b[k]).norm(), 1e-12);
  // Z-up world: the same body with axes (x, y, z) -> (x, -z, y)
  std::vector<Eigen::Vector3d> zup, c;
  for (const auto& p : body) zup.emplace_back(p.x(), -p.z(), p.y());
  normalise_stones(zup, 1, set, 2, false, c);
  // in the normalised frame of a Z-up world, Y' = world Z = up, X' = left: same numbers
  for (size_t k = 0; k < a.size(); ++k) EXPECT_LT((a[k] - c[k]).norm(), 1e-12);
  // scale normalisation makes a twice-as-big body identical
  std::vector<Eigen::Vector3d> big, s1, s2;
  for (const auto& p : body) big.push_back(2 * p);
  normalise_stones(body, 1, set, 1, true, s1);
  normalise_stones(big, 1, set, 1, true, s2);
  for (size_t k = 0; k < a.size(); ++k) EXPECT_LT((s1[k] - s2[k]).norm(), 1e-12);
}

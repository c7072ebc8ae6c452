// Metric functions against hand-computed values: wrapped angles, constant targets, MPLAE, range
// of motion, MPJPE, Procrustes (PA-MPJPE), and the OLS baseline.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "nn/rng.h"
#include "train/metrics.h"

using namespace stickbot;
using train::angle_diff_deg;

namespace {
constexpr double kRad = M_PI / 180;
}

TEST(AngleMetrics, WrapAroundAndHandComputedValues) {
  EXPECT_NEAR(angle_diff_deg(179 * kRad, -179 * kRad), -2.0, 1e-9);
  EXPECT_NEAR(angle_diff_deg(-179 * kRad, 179 * kRad), 2.0, 1e-9);
  EXPECT_NEAR(angle_diff_deg(10 * kRad, 370 * kRad), 0.0, 1e-9);
  // Limb 0: truth 170, -170, 180 deg; prediction -175, 175, 170: errors 15, -15, -10 (wrapped).
  // Limb 1: truth constant 0, predictions 1 deg off: a constant target.
  nn::Mat<float> t(2, 3), p(2, 3);
  t << 170, -170, 180, 0, 0, 0;
  p << -175, 175, 170, 1, -1, 1;
  t *= float(kRad);
  p *= float(kRad);
  const train::AngleMetrics m = train::angle_metrics(p, t, nn::Mat<float>());
  ASSERT_EQ(m.limbs.size(), 2u);
  EXPECT_NEAR(m.limbs[0].mse_deg2, (225 + 225 + 100) / 3.0, 1e-3);
  EXPECT_NEAR(m.limbs[0].rmse_deg, std::sqrt(550 / 3.0), 1e-4);
  EXPECT_NEAR(m.limbs[0].mae_deg, 40 / 3.0, 1e-4);
  // Circular mean of 170, -170, 180 is 180; deviations -10, 10, 0 -> SS_tot 200; SS_res 550.
  EXPECT_NEAR(m.limbs[0].r2, 1 - 550.0 / 200.0, 1e-4);
  EXPECT_NEAR(m.limbs[0].rom_true_deg, 20, 1e-3);
  EXPECT_NEAR(m.limbs[0].rom_pred_deg, 15, 1e-3);  // -5, 5, -10 around 180
  EXPECT_TRUE(m.limbs[1].constant);
  EXPECT_TRUE(std::isnan(m.limbs[1].r2));
  EXPECT_FALSE(m.limbs[0].constant);
  // Means skip the constant limb.
  EXPECT_NEAR(m.rmse_deg_mean, m.limbs[0].rmse_deg, 1e-9);
  EXPECT_NEAR(m.mplae_deg, 40 / 3.0, 1e-4);
  // Weights drop labels: only the first frame of limb 0.
  nn::Mat<float> w = nn::Mat<float>::Zero(2, 3);
  w(0, 0) = 1;
  w.row(1).setOnes();
  const train::AngleMetrics mw = train::angle_metrics(p, t, w);
  EXPECT_EQ(mw.limbs[0].frames, 1);
  EXPECT_NEAR(mw.limbs[0].rmse_deg, 15, 1e-4);
}

TEST(PositionMetrics, MpjpeAndProcrustes) {
  // Two joints; prediction off by (3,4,0) mm at joint 0 and 0 at joint 1.
  nn::Mat<float> t(6, 1), p(6, 1);
  t << 0, 0, 0, 1, 0, 0;
  p << 0.003f, 0.004f, 0, 1, 0, 0;
  std::vector<double> per;
  EXPECT_NEAR(train::mpjpe_mm(p, t, &per), 2.5, 1e-4);
  EXPECT_NEAR(per[0], 5.0, 1e-4);
  EXPECT_NEAR(per[1], 0.0, 1e-6);
  // A rotated, scaled and shifted copy aligns perfectly: PA-MPJPE 0, MPJPE not.
  Eigen::Matrix3Xd pose(3, 5);
  pose << 0, 0.2, -0.2, 0.1, 0.3, 0, 0.5, 0.4, -0.6, -0.5, 0, 0.1, -0.1, 0.05, 0.2;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3Xd moved = ((1.3 * R * pose).colwise() + Eigen::Vector3d(0.5, -1, 2));
  nn::Mat<float> a(15, 1), b(15, 1);
  for (int j = 0; j < 5; ++j)
    for (int d = 0; d < 3; ++d) {
      a(3 * j + d, 0) = float(moved(d, j));
      b(3 * j + d, 0) = float(pose(d, j));
    }
  EXPECT_LT(train::pa_mpjpe_mm(a, b), 1e-3);
  EXPECT_GT(train::mpjpe_mm(a, b), 100);
  // N-MPJPE undoes scale only: a pose at 1.3x its size scores 0, a turned one does not.
  nn::Mat<float> big(15, 1), turned(15, 1);
  for (int j = 0; j < 5; ++j)
    for (int d = 0; d < 3; ++d) {
      big(3 * j + d, 0) = float(1.3 * pose(d, j));
      turned(3 * j + d, 0) = float((R * pose)(d, j));
    }
  EXPECT_GT(train::mpjpe_mm(big, b), 30);
  EXPECT_LT(train::n_mpjpe_mm(big, b), 1e-3);
  EXPECT_GT(train::n_mpjpe_mm(turned, b), 30);
  // By hand: truth (1, 0, 0) and (0, 1, 0), prediction (2, 0, 0) and (0, 0, 0): s = 2 / 4, the
  // scaled prediction (1, 0, 0), (0, 0, 0): errors 0 and 1 m, mean 500 mm.
  nn::Mat<float> hp(6, 1), ht(6, 1);
  hp << 2, 0, 0, 0, 0, 0;
  ht << 1, 0, 0, 0, 1, 0;
  per.clear();
  EXPECT_NEAR(train::n_mpjpe_mm(hp, ht, &per), 500.0, 1e-6);
  EXPECT_NEAR(per[1], 1000.0, 1e-6);
  // No reflections: a mirrored pose cannot align perfectly.
  Eigen::Matrix3Xd mirrored = pose;
  mirrored.row(0) *= -1;
  const Eigen::Matrix3Xd aligned = train::procrustes_align(mirrored, pose);
  EXPECT_GT((aligned - pose).norm(), 1e-3);
}

TEST(Ols, RecoversALinearMap) {
  nn::Mat<float> x(3, 200), y(2, 200);
  nn::Rng rng(1);
  for (int i = 0; i < 200; ++i) {
    for (int k = 0; k < 3; ++k) x(k, i) = float(rng.normal());
    y(0, i) = 2 * x(0, i) - x(2, i) + 0.5f;
    y(1, i) = -3 * x(1, i) + 1.0f;
  }
  const train::OlsModel m = train::OlsModel::fit(x, y, nn::Mat<float>());
  EXPECT_LE((m.predict(x) - y).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_NEAR(m.W(0, 3), 0.5, 1e-3);
  // Weighted: samples with weight 0 are ignored even when their targets are garbage.
  nn::Mat<float> w = nn::Mat<float>::Ones(2, 200), yb = y;
  for (int i = 0; i < 50; ++i) { w(0, i) = 0; yb(0, i) = 1000; }
  const train::OlsModel mw = train::OlsModel::fit(x, yb, w);
  EXPECT_LE((mw.predict(x) - y).cwiseAbs().maxCoeff(), 1e-3);
}

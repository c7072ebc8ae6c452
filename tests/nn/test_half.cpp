// Half-precision weights (nn/half.h): the binary16 conversions against the IEEE definition
// (every half value, nearest-even rounding checked against the neighbouring halves in double),
// the half GEMV against a double product of the same rounded weights for shapes with row and
// column tails and 1-4 columns, and a network with half weights: close to the float network (by
// the rounding of the weights, not more), identical when the batch is too big for the half path,
// following weight changes, falling back to float for weights beyond the half range, and
// allocation-free per frame.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "nn/builder.h"
#include "nn/half.h"
#include "nn/network.h"
#include "tests/common/alloc_counter.h"
#include "tests/nn/gradcheck.h"

using namespace stickbot;

TEST(Half, EveryHalfValueConvertsToFloatAndBackExactly) {
  for (uint32_t h = 0; h < 65536; ++h) {
    const float f = nn::half_to_float(uint16_t(h));
    const uint32_t exponent = (h >> 10) & 31u, mantissa = h & 1023u;
    if (exponent == 31 && mantissa != 0) {
      EXPECT_TRUE(std::isnan(f)) << h;
      EXPECT_TRUE(std::isnan(nn::half_to_float(nn::float_to_half(f)))) << h;
      continue;
    }
    // the value by the format's definition
    const double magnitude = exponent == 31 ? std::numeric_limits<double>::infinity()
                             : exponent == 0 ? std::ldexp(double(mantissa), -24)
                                             : std::ldexp(1.0 + mantissa / 1024.0, int(exponent) - 15);
    const double expected = (h & 0x8000u) ? -magnitude : magnitude;
    ASSERT_EQ(double(f), expected) << h;
    ASSERT_EQ(nn::float_to_half(f), uint16_t(h)) << h;
  }
}

TEST(Half, FloatsRoundToTheNearestHalfTiesToEven) {
  nn::Rng rng(7);
  int checked = 0;
  for (int i = 0; i < 200000; ++i) {
    // magnitudes from 2^-27 (below the smallest subnormal) to 2^17 (beyond the largest half)
    const float f = float(std::ldexp(1.0 + rng.uniform(), int(std::floor(-27.0 + 44.0 * rng.uniform()))) * (i % 2 ? -1 : 1));
    const uint16_t h = nn::float_to_half(f);
    const double got = nn::half_to_float(h);
    if (std::abs(f) >= 65520.0f) {  // beyond max + half an ulp: infinity
      EXPECT_TRUE(std::isinf(got)) << f;
      continue;
    }
    // no other half is nearer, and a tie goes to the even mantissa
    const double e = std::abs(got - double(f));
    for (const int d : {-1, 1}) {
      const uint16_t n = uint16_t(int(h) + d);
      if (((n ^ h) & 0x8000u) || ((n >> 10) & 31u) == 31) continue;
      const double en = std::abs(double(nn::half_to_float(n)) - double(f));
      ASSERT_LE(e, en) << f;
      if (e == en) {
        ASSERT_EQ(h & 1u, 0u) << f << " tie";
      }
    }
    ++checked;
  }
  EXPECT_GT(checked, 150000);
  EXPECT_EQ(nn::float_to_half(65504.0f), 0x7bffu);
  EXPECT_EQ(nn::float_to_half(65519.0f), 0x7bffu);
  EXPECT_EQ(nn::float_to_half(65520.0f), 0x7c00u);
  EXPECT_EQ(nn::float_to_half(-std::numeric_limits<float>::infinity()), 0xfc00u);
  EXPECT_EQ(nn::float_to_half(std::ldexp(1.0f, -25)), 0u);       // the tie below the smallest subnormal: even (0)
  EXPECT_EQ(nn::float_to_half(std::ldexp(1.5f, -25)), 1u);       // above the tie: the smallest subnormal
  EXPECT_EQ(nn::float_to_half(-0.0f), 0x8000u);
}

TEST(Half, GemvEqualsTheDoubleProductOfTheRoundedWeights) {
  struct Shape { nn::Index rows, cols; };
  for (const Shape s : {Shape{1024, 34}, Shape{51, 1024}, Shape{59, 40}, Shape{7, 13}, Shape{16, 8}, Shape{1, 1}})
    for (nn::Index n = 1; n <= nn::kHalfMaxColumns; ++n) {
      const nn::Mat<float> W = test::random_mat(s.rows, s.cols, 3).cast<float>();
      std::vector<uint16_t> h(size_t(W.size()));
      nn::to_half(W.data(), W.size(), h.data());
      nn::Mat<double> Wh(s.rows, s.cols);
      for (nn::Index i = 0; i < W.size(); ++i) Wh.data()[i] = nn::half_to_float(h[size_t(i)]);
      const nn::Index ldx = s.cols + 3, ldy = s.rows + 5;  // strided columns
      const nn::Mat<float> X = test::random_mat(ldx, n, 4).cast<float>();
      nn::Mat<float> Y = nn::Mat<float>::Constant(ldy, n, 99.0f);
      nn::half_gemv(h.data(), s.rows, s.cols, X.data(), ldx, n, Y.data(), ldy);
      const nn::Mat<double> ref = Wh * X.topRows(s.cols).cast<double>();
      const double scale = ref.cwiseAbs().maxCoeff();
      const double err = (Y.topRows(s.rows).cast<double>() - ref).cwiseAbs().maxCoeff();
      EXPECT_LE(err, 1e-6 * scale * std::sqrt(double(s.cols))) << s.rows << "x" << s.cols << " n " << n;
      EXPECT_EQ((Y.bottomRows(ldy - s.rows).array() != 99.0f).count(), 0) << "wrote past the rows";
    }
}

namespace {

double max_rel_diff(const nn::Mat<float>& a, const nn::Mat<float>& b) {
  return double((a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff());
}

}  // namespace

TEST(Half, NetworkWithHalfWeightsIsCloseToFloatByTheWeightRounding) {
  const nlohmann::json arch = nn::martinez_architecture({34, 51, 256, 2, 0.5, true, 1.0});
  nn::Network<float> ref(arch, 5), half(arch, 5);
  half.set_half_weights(true);
  EXPECT_TRUE(half.half_weights());
  for (const nn::Index batch : {1, 2, 4}) {
    const nn::Mat<float> x = test::random_mat(34, batch, 9).cast<float>();
    const nn::Mat<float> a = ref.forward(x, nn::Mode::Infer), b = half.forward(x, nn::Mode::Infer);
    const double d = max_rel_diff(b, a);
    EXPECT_GT(d, 1e-6) << "batch " << batch << ": the half path did not run";
    EXPECT_LT(d, 5e-3) << "batch " << batch;  // per-weight rounding 2^-11, through 6 layers
  }
  // too many columns for the half path: the float GEMM, bit for bit
  const nn::Mat<float> x5 = test::random_mat(34, nn::kHalfMaxColumns + 1, 9).cast<float>();
  const nn::Mat<float> a5 = ref.forward(x5, nn::Mode::Infer);
  EXPECT_EQ(half.forward(x5, nn::Mode::Infer), a5);
  // Eval and Train never use it
  EXPECT_EQ(half.forward(x5.leftCols(1), nn::Mode::Eval), ref.forward(x5.leftCols(1), nn::Mode::Eval));
}

TEST(Half, FollowsWeightChangesAndKeepsFloatBeyondTheHalfRange) {
  const nlohmann::json arch = {{"type", "sequential"},
                               {"layers", {{{"type", "linear"}, {"in", 10}, {"out", 12}}, {{"type", "relu"}},
                                           {{"type", "linear"}, {"in", 12}, {"out", 3}}}}};
  nn::Network<float> ref(arch, 2), half(arch, 2);
  half.set_half_weights(true);
  const nn::Mat<float> x = test::random_mat(10, 1, 1).cast<float>();
  half.forward(x, nn::Mode::Infer);  // fills the half copies
  for (nn::Network<float>* n : {&ref, &half}) {
    n->find_param("0.weight")->W() *= 3.0f;
    n->touch_params();
  }
  const nn::Mat<float> a = ref.forward(x, nn::Mode::Infer);
  EXPECT_LT(max_rel_diff(half.forward(x, nn::Mode::Infer), a), 2e-3) << "stale half copy after a weight change";
  for (nn::Network<float>* n : {&ref, &half}) {
    n->find_param("2.weight")->W()(0, 0) = 1e6f;  // beyond binary16
    n->touch_params();
  }
  const nn::Mat<float> big = ref.forward(x, nn::Mode::Infer), got = half.forward(x, nn::Mode::Infer);
  EXPECT_TRUE(got.allFinite());
  EXPECT_LT(max_rel_diff(got, big), 2e-3);  // layer 2 in float, layer 0 still half
  half.set_half_weights(false);
  EXPECT_FALSE(half.half_weights());
  EXPECT_EQ(half.forward(x, nn::Mode::Infer), big);
  nn::Network<double> d(arch, 2);
  EXPECT_THROW(d.set_half_weights(true), std::logic_error);
}

TEST(Half, OneFrameAndTheWeightPrefetchDoNotAllocate) {
  if (!test::AllocCounter::available()) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  nn::Network<float> net(nn::martinez_architecture({34, 51, 256, 2, 0.5, true, 1.0}), 5);
  net.set_half_weights(true);
  const nn::Mat<float> x = test::random_mat(34, 1, 9).cast<float>();
  net.forward(x, nn::Mode::Infer);
  const nn::Mat<float> before = net.forward(x, nn::Mode::Infer);
  test::AllocCounter c;
  for (int i = 0; i < 10; ++i) {
    net.prefetch_weights();  // the paced loop's warm-up between frames: no allocation, no change
    net.forward(x, nn::Mode::Infer);
  }
  EXPECT_EQ(c.count(), 0u);
  EXPECT_EQ(net.forward(x, nn::Mode::Infer), before);
}

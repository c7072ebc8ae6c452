// nn/softplus_table.h against log1p(exp(x)) in double: every float step near the pieces' ends,
// a dense sweep, PyTorch's threshold, infinities and NaN; and strided columns.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "nn/softplus_table.h"

using namespace stickbot;

namespace {

double softplus_ref(double x) { return x > 20 ? x : std::max(x, 0.0) + std::log1p(std::exp(-std::abs(x))); }

}  // namespace

TEST(SoftplusTable, MatchesTheDoubleSoftplusEverywhere) {
  if (!nn::softplus_table_supported(16)) GTEST_SKIP() << "built without AVX-512: the exp / log1p kernel is used";
  std::vector<float> x;
  for (double v = -45; v <= 45; v += 1.0 / 1024) x.push_back(float(v));  // dense, both signs
  for (int p = 0; p <= 32; ++p) {  // every piece boundary, a few float steps either side
    float b = float(p * 0.625);
    for (int k = 0; k < 8; ++k) b = std::nextafter(b, 0.0f);
    for (int k = 0; k < 16; ++k, b = std::nextafter(b, 100.0f)) {
      x.push_back(b);
      x.push_back(-b);
    }
  }
  x.insert(x.end(), {0.0f, -0.0f, 1e-30f, -1e-30f, 20.0f, -20.0f, 1e30f, -1e30f, std::numeric_limits<float>::denorm_min()});
  while (x.size() % 16) x.push_back(0.5f);
  std::vector<float> y = x;
  nn::softplus_table(y.data(), 16, nn::Index(y.size() / 16), 16);
  double worst = 0, worst_rel = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double ref = softplus_ref(x[i]);
    const double err = std::abs(double(y[i]) - ref);
    worst = std::max(worst, err);
    if (ref > 1e-3) worst_rel = std::max(worst_rel, err / ref);
    ASSERT_LE(err, 2.5e-7 + 1.2e-7 * ref) << "x = " << x[i];  // float rounding of large results
  }
  EXPECT_LT(worst_rel, 1e-6);
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", worst);
  RecordProperty("max_abs_error", text);
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> s = {inf, -inf, std::nanf(""), -std::nanf(""), 3, -3, 25, -25, 0, 0, 0, 0, 0, 0, 0, 0};
  nn::softplus_table(s.data(), 16, 1, 16);
  EXPECT_EQ(s[0], inf);
  EXPECT_EQ(s[1], 0.0f);
  EXPECT_TRUE(std::isnan(s[2]));
  EXPECT_TRUE(std::isnan(s[3]));
  EXPECT_NEAR(s[4], softplus_ref(3), 3e-7);
  EXPECT_EQ(s[6], 25.0f);  // beyond the threshold: x itself, as PyTorch
  EXPECT_LT(s[7], 1e-10f);
}

TEST(SoftplusTable, LeavesWhatIsBetweenStridedColumnsAlone) {
  if (!nn::softplus_table_supported(32)) GTEST_SKIP() << "built without AVX-512";
  const nn::Index rows = 32, cols = 5, ld = 40;
  std::vector<float> y(size_t(ld * cols), 7.0f), x = y;
  for (nn::Index c = 0; c < cols; ++c)
    for (nn::Index r = 0; r < rows; ++r) x[size_t(c * ld + r)] = y[size_t(c * ld + r)] = float(r - 16) * 0.7f + float(c);
  nn::softplus_table(y.data(), rows, cols, ld);
  for (nn::Index c = 0; c < cols; ++c)
    for (nn::Index r = 0; r < ld; ++r) {
      const size_t i = size_t(c * ld + r);
      if (r < rows) EXPECT_NEAR(y[i], softplus_ref(x[i]), 2.5e-7 + 1.2e-7 * softplus_ref(x[i]));
      else EXPECT_EQ(y[i], 7.0f);
    }
}

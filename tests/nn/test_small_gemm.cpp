// nn/small_gemm.h against a double-precision product: one and two operands, strided columns,
// with and without bias, every supported row count, column counts with tails.
#include <gtest/gtest.h>

#include "nn/small_gemm.h"
#include "tests/nn/gradcheck.h"

using namespace stickbot;

TEST(SmallGemm, EqualsTheDoubleProduct) {
  int checked = 0;
  for (nn::Index M = 1; M <= nn::kSmallGemmMaxRows; ++M) {
    if (!nn::small_gemm_supported(M)) continue;
    for (const nn::Index n : {1, 5, 8, 13, 64})
      for (const int n_ops : {1, 2})
        for (const bool bias : {false, true}) {
          const nn::Index K1 = 72, K2 = M, s1 = 2 * K1 + 3, s2 = 2 * K2, ldy = 2 * M + 1;
          const nn::Mat<float> W1 = test::random_mat(M, K1, 1).cast<float>(), W2 = test::random_mat(M, K2, 2).cast<float>();
          const nn::Mat<float> X1 = test::random_mat(s1, n, 3).cast<float>(), X2 = test::random_mat(s2, n, 4).cast<float>();
          const nn::Mat<float> b = test::random_mat(M, 1, 5).cast<float>();
          nn::Mat<float> Y = nn::Mat<float>::Constant(ldy, n, 7.0f);
          // column j of operand 1 starts at X1.data() + j * s1: the matrix's own columns (ld s1)
          const nn::SmallGemmOperand ops[2] = {{W1.data(), K1, X1.data(), s1}, {W2.data(), K2, X2.data(), s2}};
          nn::small_gemm(M, n, ops, n_ops, bias ? b.data() : nullptr, Y.data(), ldy);
          nn::Mat<double> ref = W1.cast<double>() * X1.topRows(K1).cast<double>();
          if (n_ops == 2) ref += W2.cast<double>() * X2.topRows(K2).cast<double>();
          if (bias) ref.colwise() += b.col(0).cast<double>();
          const double err = (Y.topRows(M).cast<double>() - ref).cwiseAbs().maxCoeff();
          EXPECT_LE(err, 1e-4) << "M " << M << " n " << n << " ops " << n_ops << " bias " << bias;
          EXPECT_EQ((Y.bottomRows(ldy - M).array() != 7.0f).count(), 0) << "wrote past M rows";
          ++checked;
        }
  }
  if (checked == 0) GTEST_SKIP() << "built without AVX2 + FMA: small_gemm is not used";
  EXPECT_GE(checked, 4 * 5 * 2 * 2);
}

// nn/gemm.h against Eigen's plain products in double, for every column count path: one or two
// columns (per-column GEMV), more (BLAS or Eigen GEMM), with beta 0, 1 and in between.
#include <gtest/gtest.h>

#include "nn/gemm.h"

using namespace stickbot::nn;

TEST(Gemm, EveryColumnCountMatchesThePlainProduct) {
  const Index M = 37, K = 29;
  for (Index n : {1, 2, 3, 17}) {
    for (double beta : {0.0, 1.0, 0.5}) {
      const Mat<double> A = Mat<double>::Random(M, K), At = Mat<double>::Random(K, M);
      const Mat<double> B = Mat<double>::Random(K, n), Bt = Mat<double>::Random(n, K);
      const Mat<double> C0 = Mat<double>::Random(M, n);
      Mat<double> c1 = C0, c2 = C0, c3 = C0;
      gemm_nn<double>(c1, A, B, beta, 2.0);
      gemm_tn<double>(c2, At, B, beta, 2.0);
      gemm_nt<double>(c3, A, Bt, beta, 2.0);
      EXPECT_LT((c1 - (2.0 * A * B + beta * C0)).cwiseAbs().maxCoeff(), 1e-12) << "nn n=" << n << " beta=" << beta;
      EXPECT_LT((c2 - (2.0 * At.transpose() * B + beta * C0)).cwiseAbs().maxCoeff(), 1e-12) << "tn n=" << n;
      EXPECT_LT((c3 - (2.0 * A * Bt.transpose() + beta * C0)).cwiseAbs().maxCoeff(), 1e-12) << "nt n=" << n;
      Mat<float> f = C0.cast<float>();  // the float path (BLAS when built with it)
      gemm_nn<float>(f, A.cast<float>(), B.cast<float>(), float(beta), 2.f);
      EXPECT_LT((f.cast<double>() - (2.0 * A * B + beta * C0)).cwiseAbs().maxCoeff(), 1e-4) << "float n=" << n;
    }
  }
}

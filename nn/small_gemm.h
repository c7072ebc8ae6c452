// nn/small_gemm.h — products with few output rows (M <= 64) over many columns, for inference.
//
// Why: the STONES network's layers are 64, 32 and 16 wide with 72, 64 and 32 inputs. A BLAS
// GEMM first copies ("packs") the activation matrix for every such product — about a sixth of
// the time at these sizes — and the bias and the activation are further passes over memory.
// Here each tile of columns is computed in registers straight from the weights (column-major, so
// W(:, k) is already contiguous) and the columns, and the bias is added on the way out.
//
// Contract
//   small_gemm_supported(M)  true when M is a multiple of the vector width (16 floats with
//                            AVX-512, 8 otherwise) and at most kSmallGemmMaxRows.
//   small_gemm(M, n, A, X, b, Y, ldy)
//       Y(:, j) = b + sum_p A[p].W X[p](:, j)  for j < n, for the 1 or 2 operands in A / X;
//       A[p].W: M x A[p].K column-major (ld M); X[p].data + j * X[p].stride is column j
//       (A[p].K values); b may be null (no bias); Y + j * ldy is output column j (M values).
//       Requires small_gemm_supported(M). No allocation, one thread (callers split columns).
#pragma once

#include "nn/tensor.h"

namespace stickbot::nn {

constexpr Index kSmallGemmMaxRows = 64;

struct SmallGemmOperand {
  const float* W = nullptr;  // M x K, column-major
  Index K = 0;
  const float* data = nullptr;  // column j at data + j * stride
  Index stride = 0;
};

bool small_gemm_supported(Index M);
void small_gemm(Index M, Index n, const SmallGemmOperand* ops, int n_ops, const float* b, float* Y, Index ldy);

}  // namespace stickbot::nn

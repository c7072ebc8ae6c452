// nn/softplus_table.h — Softplus (beta 1, PyTorch's threshold 20) on a table of polynomials, for
// the fused recurrent Infer path (nn/rnn_cell.cpp), where it was a third of STONES inference.
//
// Why: log(1 + e^x) = max(x, 0) + g(|x|) with g(a) = log1p(e^-a). The exp-then-log1p form costs
// ~60 vector instructions per 16 values. Here g on [0, 20) is 32 pieces of width 0.625, each a
// degree-6 polynomial in the offset from the piece's centre (Chebyshev interpolation, fitted in
// double at start-up); one vector permute per coefficient fetches every lane's piece. About 20
// instructions. Beyond 20, g < 2.1e-9 is dropped (PyTorch returns x there).
//
// Contract
//   softplus_table_supported(rows)  true when built for AVX-512 and rows is a multiple of 16.
//   softplus_table(y, rows, cols, ld)
//       y(i, j) = softplus(y(i, j)) in place for i < rows, j < cols; column j at y + j * ld.
//       Absolute error <= 2.5e-7 (tests/nn/test_softplus_table.cpp); +inf -> +inf, -inf -> 0,
//       NaN -> NaN. Requires softplus_table_supported(rows). No allocation, one thread.
#pragma once

#include "nn/tensor.h"

namespace stickbot::nn {

bool softplus_table_supported(Index rows);
void softplus_table(float* y, Index rows, Index cols, Index ld);

}  // namespace stickbot::nn

// nn/half.h — IEEE binary16 ("half") copies of weight matrices for memory-bound inference.
//
// Why: one frame at a time (batch 1) a Linear layer reads every weight once per frame, so its
// cost is the bytes it streams, not the flops. A paced real-time loop (120 Hz) finds its weights
// evicted from cache between frames; half the bytes is then close to half the time. The maths
// stays float: weights are rounded once to half, widened back to float as they are read, and
// every product and sum is done in float.
//
// Contract
//   float_to_half(f)   round to nearest, ties to even; |f| > 65504 (after rounding) -> +-inf,
//                      NaN stays NaN, magnitudes up to 2^-25 round to +-0 (IEEE 754 binary16).
//   half_to_float(h)   exact.
//   to_half(src, n, dst)  the same for n values.
//   half_gemv(W, rows, cols, x, ldx, n, y, ldy)
//                      y(:, k) = W x(:, k) for the n <= kHalfMaxColumns columns of x (cols
//                      values each, ldx apart) into y (rows values each, ldy apart).
//                      W: rows x cols half values, column-major. y is overwritten. Reads W
//                      once for all n columns. No allocation. AVX2 + F16C when compiled for
//                      them, portable scalar code otherwise (same results up to summation order).
#pragma once

#include <cstdint>

#include "nn/tensor.h"

namespace stickbot::nn {

constexpr Index kHalfMaxColumns = 4;
constexpr float kHalfMax = 65504.0f;  // the largest finite binary16 value

uint16_t float_to_half(float f);
float half_to_float(uint16_t h);
void to_half(const float* src, Index n, uint16_t* dst);
void half_gemv(const uint16_t* W, Index rows, Index cols, const float* x, Index ldx, Index n, float* y, Index ldy);

}  // namespace stickbot::nn

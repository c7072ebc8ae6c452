#include "nn/small_gemm.h"

#include <algorithm>
#include <cstring>

#if defined(__AVX512F__) || (defined(__AVX2__) && defined(__FMA__))
#include <immintrin.h>
#define STICKBOT_SMALL_GEMM 1
#endif

namespace stickbot::nn {

#ifdef STICKBOT_SMALL_GEMM

namespace {

#ifdef __AVX512F__
using vf = __m512;
constexpr Index kWidth = 16;
constexpr int kAccumulators = 24;  // of 32 registers: the rest hold W(:, k) and x(k, j)
inline vf load(const float* p) { return _mm512_loadu_ps(p); }
inline void store(float* p, vf v) { _mm512_storeu_ps(p, v); }
inline vf splat(float s) { return _mm512_set1_ps(s); }
inline vf fmadd(vf a, vf b, vf c) { return _mm512_fmadd_ps(a, b, c); }
inline vf zero() { return _mm512_setzero_ps(); }
#else
using vf = __m256;
constexpr Index kWidth = 8;
constexpr int kAccumulators = 12;  // of 16 registers
inline vf load(const float* p) { return _mm256_loadu_ps(p); }
inline void store(float* p, vf v) { _mm256_storeu_ps(p, v); }
inline vf splat(float s) { return _mm256_set1_ps(s); }
inline vf fmadd(vf a, vf b, vf c) { return _mm256_fmadd_ps(a, b, c); }
inline vf zero() { return _mm256_setzero_ps(); }
#endif

constexpr int kMaxTiles = int(kSmallGemmMaxRows / kWidth);

// MR vectors of rows (M = MR * kWidth) x NR columns, all in registers: per k one load of each
// vector of W(:, k), one broadcast of each x(k, j), MR * NR multiply-adds.
template <int MR, int NR>
void tile(const SmallGemmOperand* ops, int n_ops, const float* b, float* Y, Index ldy, Index j0) {
  constexpr Index M = MR * kWidth;
  vf acc[NR][MR];
  for (int r = 0; r < MR; ++r) {
    const vf bias = b ? load(b + r * kWidth) : zero();
    for (int c = 0; c < NR; ++c) acc[c][r] = bias;
  }
  for (int p = 0; p < n_ops; ++p) {
    const SmallGemmOperand& op = ops[p];
    const float* x = op.data + j0 * op.stride;
    for (Index k = 0; k < op.K; ++k) {
      vf w[MR];
      for (int r = 0; r < MR; ++r) w[r] = load(op.W + k * M + r * kWidth);
      for (int c = 0; c < NR; ++c) {
        const vf xv = splat(x[c * op.stride + k]);
        for (int r = 0; r < MR; ++r) acc[c][r] = fmadd(w[r], xv, acc[c][r]);
      }
    }
  }
  for (int c = 0; c < NR; ++c)
    for (int r = 0; r < MR; ++r) store(Y + (j0 + c) * ldy + r * kWidth, acc[c][r]);
}

// The last n % NR columns as one narrower tile (R = their count).
template <int MR, int R>
void tail(Index r, const SmallGemmOperand* ops, int n_ops, const float* b, float* Y, Index ldy, Index j) {
  if constexpr (R > 0) {
    if (r == R) return tile<MR, R>(ops, n_ops, b, Y, ldy, j);
    tail<MR, R - 1>(r, ops, n_ops, b, Y, ldy, j);
  }
}

template <int MR>
void columns(Index n, const SmallGemmOperand* ops, int n_ops, const float* b, float* Y, Index ldy) {
  constexpr int NR = std::min(8, kAccumulators / MR);
  Index j = 0;
  for (; j + NR <= n; j += NR) tile<MR, NR>(ops, n_ops, b, Y, ldy, j);
  tail<MR, NR - 1>(n - j, ops, n_ops, b, Y, ldy, j);
}

}  // namespace

bool small_gemm_supported(Index M) { return M > 0 && M % kWidth == 0 && M <= kSmallGemmMaxRows; }

void small_gemm(Index M, Index n, const SmallGemmOperand* ops, int n_ops, const float* b, float* Y, Index ldy) {
  static_assert(kMaxTiles >= 4 && kMaxTiles <= 8, "a dispatch case per row tile count");
  switch (M / kWidth) {
    case 1: return columns<1>(n, ops, n_ops, b, Y, ldy);
    case 2: return columns<2>(n, ops, n_ops, b, Y, ldy);
    case 3: return columns<3>(n, ops, n_ops, b, Y, ldy);
    case 4: return columns<4>(n, ops, n_ops, b, Y, ldy);
#ifndef __AVX512F__
    case 5: return columns<5>(n, ops, n_ops, b, Y, ldy);
    case 6: return columns<6>(n, ops, n_ops, b, Y, ldy);
    case 7: return columns<7>(n, ops, n_ops, b, Y, ldy);
    case 8: return columns<8>(n, ops, n_ops, b, Y, ldy);
#endif
    default: eigen_assert(false && "small_gemm: unsupported row count");
  }
}

#else  // no AVX2 + FMA: callers keep their GEMM path

bool small_gemm_supported(Index) { return false; }
void small_gemm(Index, Index, const SmallGemmOperand*, int, const float*, float*, Index) {
  eigen_assert(false && "small_gemm: not built for this CPU");
}

#endif

}  // namespace stickbot::nn

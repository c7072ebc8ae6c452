#include "nn/softplus_table.h"

#include <Eigen/LU>
#include <cmath>

#ifdef __AVX512F__
#include <immintrin.h>
#endif

namespace stickbot::nn {

#ifdef __AVX512F__

namespace {

constexpr int kPieces = 32, kDegree = 6;
constexpr double kEnd = 20.0, kWidth = kEnd / kPieces;

// coef[j][p]: the t^j coefficient of piece p, t = a - centre(p) in [-kWidth/2, kWidth/2].
struct Table {
  alignas(64) float coef[kDegree + 1][kPieces];
  Table() {
    constexpr int n = kDegree + 1;
    const double half = kWidth / 2;
    for (int p = 0; p < kPieces; ++p) {
      const double centre = (p + 0.5) * kWidth;
      // interpolate at the Chebyshev nodes u_k of [-1, 1] (t = half u): solve V b = g
      Eigen::Matrix<double, n, n> V;
      Eigen::Matrix<double, n, 1> g;
      for (int k = 0; k < n; ++k) {
        const double u = std::cos(M_PI * (k + 0.5) / n);
        for (int j = 0; j < n; ++j) V(k, j) = std::pow(u, j);
        g[k] = std::log1p(std::exp(-(centre + half * u)));
      }
      const Eigen::Matrix<double, n, 1> b = V.partialPivLu().solve(g);
      for (int j = 0; j < n; ++j) coef[j][p] = float(b[j] / std::pow(half, j));
    }
  }
};

const Table& table() {
  static const Table t;
  return t;
}

inline __m512 softplus16(__m512 x, const __m512 (&lo)[kDegree + 1], const __m512 (&hi)[kDegree + 1]) {
  const __m512 a = _mm512_abs_ps(x);
  // piece index: floor(a / width), at most kPieces - 1 (NaN converts to INT_MIN: lane garbage,
  // but t stays NaN and so does the result)
  const __m512i p = _mm512_min_epi32(_mm512_cvttps_epi32(_mm512_mul_ps(a, _mm512_set1_ps(float(1 / kWidth)))),
                                     _mm512_set1_epi32(kPieces - 1));
  const __m512 centre = _mm512_fmadd_ps(_mm512_cvtepi32_ps(p), _mm512_set1_ps(float(kWidth)), _mm512_set1_ps(float(kWidth / 2)));
  const __m512 t = _mm512_sub_ps(a, centre);
  __m512 g = _mm512_permutex2var_ps(lo[kDegree], p, hi[kDegree]);
  for (int j = kDegree - 1; j >= 0; --j) g = _mm512_fmadd_ps(g, t, _mm512_permutex2var_ps(lo[j], p, hi[j]));
  g = _mm512_mask_mov_ps(g, _mm512_cmp_ps_mask(a, _mm512_set1_ps(float(kEnd)), _CMP_GE_OQ), _mm512_setzero_ps());
  return _mm512_add_ps(_mm512_max_ps(x, _mm512_setzero_ps()), g);  // max(NaN, 0) is 0, g keeps the NaN
}

}  // namespace

bool softplus_table_supported(Index rows) { return rows > 0 && rows % 16 == 0; }

void softplus_table(float* y, Index rows, Index cols, Index ld) {
  const Table& T = table();
  __m512 lo[kDegree + 1], hi[kDegree + 1];  // the 32 pieces' coefficients as two 16-lane halves
  for (int j = 0; j <= kDegree; ++j) {
    lo[j] = _mm512_load_ps(T.coef[j]);
    hi[j] = _mm512_load_ps(T.coef[j] + 16);
  }
  for (Index c = 0; c < cols; ++c) {
    float* col = y + c * ld;
    for (Index i = 0; i < rows; i += 16) _mm512_storeu_ps(col + i, softplus16(_mm512_loadu_ps(col + i), lo, hi));
  }
}

#else  // without AVX-512 callers keep the exp / log1p kernel of nn/act_kernels.h

bool softplus_table_supported(Index) { return false; }
void softplus_table(float*, Index, Index, Index) { eigen_assert(false && "softplus_table: not built for this CPU"); }

#endif

}  // namespace stickbot::nn

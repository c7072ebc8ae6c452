#include "nn/half.h"

#include <cstring>

#if defined(__F16C__) && defined(__FMA__) && defined(__AVX2__)
#include <immintrin.h>
#define STICKBOT_HALF_F16C 1
#endif

namespace stickbot::nn {

namespace {

uint32_t bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

float from_bits(uint32_t u) {
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

}  // namespace

// Bit manipulation after F. Giesen's float_to_half_fast3_rtne / half_to_float (public domain).
uint16_t float_to_half(float value) {
  const uint32_t f32_infinity = 255u << 23, f16_overflow = (127u + 16) << 23;  // 2^16
  const float denorm_magic = from_bits(((127u - 15) + (23 - 10) + 1) << 23);
  uint32_t u = bits(value);
  const uint32_t sign = u & 0x80000000u;
  u ^= sign;
  uint16_t o;
  if (u >= f16_overflow) {
    o = u > f32_infinity ? 0x7e00 : 0x7c00;  // NaN -> quiet NaN, too big -> inf
  } else if (u < (113u << 23)) {
    // half subnormal or zero: adding the magic number lines the 10 mantissa bits up at the
    // bottom of the float, and the float addition rounds to nearest even
    o = uint16_t(bits(from_bits(u) + denorm_magic) - bits(denorm_magic));
  } else {
    const uint32_t odd = (u >> 13) & 1u;
    u += (uint32_t(15 - 127) << 23) + 0xfffu + odd;  // rebias, round to nearest even
    o = uint16_t(u >> 13);                            // a carry into the exponent rounds up to inf
  }
  return uint16_t(o | (sign >> 16));
}

float half_to_float(uint16_t h) {
  const uint32_t shifted_exponent = 0x7c00u << 13;
  uint32_t o = (uint32_t(h) & 0x7fffu) << 13;
  const uint32_t exponent = shifted_exponent & o;
  o += uint32_t(127 - 15) << 23;
  if (exponent == shifted_exponent) {
    o += uint32_t(128 - 16) << 23;  // inf / NaN
  } else if (exponent == 0) {       // zero / subnormal: renormalise through a float subtraction
    o += 1u << 23;
    o = bits(from_bits(o) - from_bits(113u << 23));
  }
  return from_bits(o | ((uint32_t(h) & 0x8000u) << 16));
}

void to_half(const float* src, Index n, uint16_t* dst) {
  for (Index i = 0; i < n; ++i) dst[i] = float_to_half(src[i]);
}

namespace {

#ifdef __AVX512F__
// y(i .. i+16, k) += W(i .. i+16, sweep) x(sweep, k) for a sweep's 8 weight columns at w, x at
// the sweep's first column; Masked: only the rows in m (AVX-512 BW + VL).
template <int N, bool Masked>
inline void rows16(const uint16_t* w, Index rows, Index i, const float* x, Index ldx, float* y, Index ldy, __mmask16 m) {
  constexpr Index kSweep = 8;
  __m512 wc[kSweep];
  for (Index c = 0; c < kSweep; ++c) {
    const uint16_t* p = w + c * rows + i;
    if constexpr (Masked) wc[c] = _mm512_cvtph_ps(_mm256_maskz_loadu_epi16(m, p));
    else wc[c] = _mm512_cvtph_ps(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)));
  }
  for (int k = 0; k < N; ++k) {
    const float* xk = x + k * ldx;
    float* yk = y + k * ldy + i;
    __m512 acc;
    if constexpr (Masked) acc = _mm512_maskz_loadu_ps(m, yk);
    else acc = _mm512_loadu_ps(yk);
    for (Index c = 0; c < kSweep; ++c) acc = _mm512_fmadd_ps(wc[c], _mm512_set1_ps(xk[c]), acc);
    if constexpr (Masked) _mm512_mask_storeu_ps(yk, m, acc);
    else _mm512_storeu_ps(yk, acc);
  }
}
#endif

// y(:, k) += W(:, j) x(j, k) over all j, N columns of x at once. Eight weight columns per sweep
// over y (16 rows per vector with AVX-512, else 8): eight sequential read streams keep the
// memory system busy when W comes from DRAM,
// while y (rows floats per column) stays in L1.
template <int N>
void gemv_accumulate(const uint16_t* W, Index rows, Index cols, const float* x, Index ldx, float* y, Index ldy) {
  constexpr Index kSweep = 8;
  Index j = 0;
#ifdef STICKBOT_HALF_F16C
  const Index rows8 = rows & ~Index(7);
  for (; j + kSweep <= cols; j += kSweep) {
    const uint16_t* w = W + j * rows;
    Index i = 0;
#ifdef __AVX512F__
    for (; i + 16 <= rows; i += 16) rows16<N, false>(w, rows, i, x + j, ldx, y, ldy, 0);  // half the instructions per weight
#if defined(__AVX512BW__) && defined(__AVX512VL__)
    if (i < rows) {  // the last rows % 16 under a mask (a lifting net's 69 outputs: 5 rows)
      rows16<N, true>(w, rows, i, x + j, ldx, y, ldy, __mmask16((1u << (rows - i)) - 1));
      continue;
    }
#endif
#endif
    for (; i < rows8; i += 8) {
      __m256 wc[kSweep];
      for (Index c = 0; c < kSweep; ++c)
        wc[c] = _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(w + c * rows + i)));
      for (int k = 0; k < N; ++k) {
        const float* xk = x + k * ldx + j;
        float* yk = y + k * ldy + i;
        __m256 acc = _mm256_loadu_ps(yk);
        for (Index c = 0; c < kSweep; ++c) acc = _mm256_fmadd_ps(wc[c], _mm256_broadcast_ss(xk + c), acc);
        _mm256_storeu_ps(yk, acc);
      }
    }
    for (Index i = rows8; i < rows; ++i)
      for (Index c = 0; c < kSweep; ++c) {
        const float wv = half_to_float(w[c * rows + i]);
        for (int k = 0; k < N; ++k) y[k * ldy + i] += wv * x[k * ldx + j + c];
      }
  }
#endif
  for (; j < cols; ++j) {  // the columns left over (all of them without F16C)
    const uint16_t* w = W + j * rows;
    for (Index i = 0; i < rows; ++i) {
      const float wv = half_to_float(w[i]);
      for (int k = 0; k < N; ++k) y[k * ldy + i] += wv * x[k * ldx + j];
    }
  }
}

}  // namespace

void half_gemv(const uint16_t* W, Index rows, Index cols, const float* x, Index ldx, Index n, float* y, Index ldy) {
  eigen_assert(n >= 1 && n <= kHalfMaxColumns);
  for (Index k = 0; k < n; ++k) std::memset(y + k * ldy, 0, size_t(rows) * sizeof(float));
  switch (n) {
    case 1: return gemv_accumulate<1>(W, rows, cols, x, ldx, y, ldy);
    case 2: return gemv_accumulate<2>(W, rows, cols, x, ldx, y, ldy);
    case 3: return gemv_accumulate<3>(W, rows, cols, x, ldx, y, ldy);
    default: return gemv_accumulate<4>(W, rows, cols, x, ldx, y, ldy);
  }
}

}  // namespace stickbot::nn

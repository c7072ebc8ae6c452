// nn/rng.h — small, fast, seedable random numbers with results independent of the standard
// library (so a seed means the same run on every machine and compiler).
//
//   SplitMix64  seeding and hashing
//   Rng         xoshiro256** stream: uniform(), normal() (Box-Muller), next_u64()
//   counter_u64(seed, i)   stateless: the i-th value of a stream, for parallel loops whose
//                          result must not depend on the thread count (dropout masks).
#pragma once

#include <cmath>
#include <cstdint>
#include <string_view>

namespace stickbot::nn {

inline uint64_t splitmix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// The i-th output of the SplitMix64 stream started at `seed` (one mixing round per value).
inline uint64_t counter_u64(uint64_t seed, uint64_t i) { return splitmix64(seed + i * 0x9e3779b97f4a7c15ULL); }

inline uint64_t hash_string(std::string_view s) {
  uint64_t h = 1469598103934665603ULL;  // FNV-1a
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  return splitmix64(h);
}

class Rng {
 public:
  explicit Rng(uint64_t seed = 0) { reseed(seed); }
  void reseed(uint64_t seed) {
    for (auto& w : s_) w = seed = splitmix64(seed);
    have_spare_ = false;
  }
  uint64_t next_u64() {
    const uint64_t r = rotl(s_[1] * 5, 7) * 9, t = s_[1] << 17;
    s_[2] ^= s_[0]; s_[3] ^= s_[1]; s_[1] ^= s_[2]; s_[0] ^= s_[3];
    s_[2] ^= t; s_[3] = rotl(s_[3], 45);
    return r;
  }
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return double(next_u64() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double normal() {
    if (have_spare_) { have_spare_ = false; return spare_; }
    double u, v, s;
    do { u = 2 * uniform() - 1; v = 2 * uniform() - 1; s = u * u + v * v; } while (s >= 1 || s == 0);
    const double f = std::sqrt(-2 * std::log(s) / s);
    spare_ = v * f; have_spare_ = true;
    return u * f;
  }
  // Uniform integer in [0, n).
  uint64_t below(uint64_t n) { return n ? next_u64() % n : 0; }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
  bool have_spare_ = false;
  double spare_ = 0;
};

}  // namespace stickbot::nn

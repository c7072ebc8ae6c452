#include "data/gap_fill.h"

#include <algorithm>
#include <cmath>

namespace stickbot::data {

GapReport fill_gaps(std::vector<Eigen::Vector3d>& P, int T, int K, int max_gap, std::vector<uint8_t>* flags) {
  GapReport r;
  if (flags) flags->assign(size_t(T) * K, 0);
  auto at = [&](int t, int k) -> Eigen::Vector3d& { return P[size_t(t) * K + k]; };
  auto valid = [&](int t, int k) { return t >= 0 && t < T && at(t, k).allFinite(); };
  for (int k = 0; k < K; ++k) {
    int t = 0;
    while (t < T) {
      if (valid(t, k)) {
        ++t;
        continue;
      }
      const int start = t;
      while (t < T && !valid(t, k)) ++t;
      const int end = t;  // first valid after the gap, or T
      const int len = end - start;
      r.longest_gap = std::max(r.longest_gap, len);
      for (int i = start; i < end; ++i) at(i, k).setConstant(NAN);  // partial NaN -> all NaN
      if (start == 0 || end == T) {
        ++r.edge_gaps;
        r.edge_samples += len;
        if (flags)
          for (int i = start; i < end; ++i) (*flags)[size_t(i) * K + k] = kMissing;
        continue;
      }
      if (len > max_gap) {
        ++r.long_gaps;
        r.long_samples += len;
        if (flags)
          for (int i = start; i < end; ++i) (*flags)[size_t(i) * K + k] = kMissing;
        continue;
      }
      const int a = start - 1, b = end;
      const Eigen::Vector3d pa = at(a, k), pb = at(b, k);
      const double h = double(b - a);
      auto this_point = [&](int i) -> const Eigen::Vector3d& { return at(i, k); };
      // slopes per frame from the outer neighbours: second-order one-sided differences when two
      // are there (exact for quadratics), first-order with one, the secant with none
      auto slope = [&](int at_i, int dir) -> Eigen::Vector3d {
        const Eigen::Vector3d& p0 = this_point(at_i);
        if (valid(at_i - dir, k) && valid(at_i - 2 * dir, k))
          return double(dir) * (1.5 * p0 - 2.0 * this_point(at_i - dir) + 0.5 * this_point(at_i - 2 * dir));
        if (valid(at_i - dir, k)) return double(dir) * (p0 - this_point(at_i - dir));
        return (pb - pa) / h;
      };
      const Eigen::Vector3d ma = slope(a, 1), mb = slope(b, -1);
      for (int i = start; i < end; ++i) {
        const double s = (i - a) / h, s2 = s * s, s3 = s2 * s;
        const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
        at(i, k) = h00 * pa + h10 * h * ma + h01 * pb + h11 * h * mb;
        if (flags) (*flags)[size_t(i) * K + k] = kFilled;
      }
      ++r.filled_gaps;
      r.filled_samples += len;
    }
  }
  return r;
}

}  // namespace stickbot::data

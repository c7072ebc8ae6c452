#include "data/discontinuity.h"

#include <cmath>

#include "data/rotation.h"

namespace stickbot::data {

int JumpReport::total_jumps() const {
  int n = 0;
  for (const auto& l : limbs) n += l.jumps;
  return n;
}

JumpReport repair_discontinuities(Labels& L, double fps, const DiscontinuityOptions& o) {
  JumpReport rep;
  const int T = L.frames;
  const double max_step = o.max_speed / fps;
  const int half = std::max(1, int(std::lround(o.mask_seconds * fps)));
  for (int l = 0; l < kLimbs; ++l) {
    LimbJumps& J = rep.limbs[l];
    double shift = 0;          // current branch offset (0 or pi)
    double prev = NAN;         // previous repaired value
    std::vector<int> unrepaired;
    for (int t = 0; t < T; ++t) {
      double& x = L.twist[size_t(t) * kLimbs + l];
      uint8_t& m = L.mask[size_t(t) * kLimbs + l];
      if (!std::isfinite(x)) {
        m |= kMaskMissing;
        continue;
      }
      if (std::isfinite(prev)) {
        const double raw_step = wrap_angle(x + shift - prev);
        if (std::abs(raw_step) > max_step) {
          ++J.jumps;
          J.frames.push_back(t);
          J.max_jump = std::max(J.max_jump, std::abs(raw_step));
          if (o.repair && std::abs(std::abs(raw_step) - kPi) < o.flip_tolerance) {
            shift = shift == 0 ? kPi : 0;
            ++J.flips_repaired;
          } else {
            unrepaired.push_back(t);
          }
        }
      }
      if (shift != 0) {
        x = wrap_angle(x + shift);
        m |= kMaskRepaired;
      }
      prev = x;
    }
    for (int t0 : unrepaired)
      for (int t = std::max(0, t0 - half); t < std::min(T, t0 + half); ++t) {
        uint8_t& m = L.mask[size_t(t) * kLimbs + l];
        if (!(m & kMaskJump)) ++J.masked;
        m |= kMaskJump;
      }
  }
  if (o.straight_elbow > 0 && !L.flexion.empty())
    for (int t = 0; t < T; ++t)
      for (int side = 0; side < 2; ++side)
        if (L.flexion[size_t(t) * 4 + side] < o.straight_elbow) {
          L.mask[size_t(t) * kLimbs + side] |= kMaskSingular;      // upper arm
          L.mask[size_t(t) * kLimbs + 2 + side] |= kMaskSingular;  // forearm
        }
  for (int t = 0; t < T; ++t)
    for (int side = 0; side < 2; ++side)
      L.arm_total[size_t(t) * 2 + side] = wrap_angle(L.twist[size_t(t) * kLimbs + side] + L.twist[size_t(t) * kLimbs + 2 + side]);
  return rep;
}

}  // namespace stickbot::data

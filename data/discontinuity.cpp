#include "data/discontinuity.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "data/rotation.h"

namespace stickbot::data {

int JumpReport::total_jumps() const {
  int n = 0;
  for (const auto& l : limbs) n += l.jumps;
  return n;
}

namespace {

// A half-turn step of limb l's raw twist from frame t-1 to t.
bool half_turn_step(const Labels& L, int l, int t, double max_step, double tolerance) {
  if (t < 1 || t >= L.frames) return false;
  const double a = L.twist[size_t(t - 1) * kLimbs + l], b = L.twist[size_t(t) * kLimbs + l];
  if (!std::isfinite(a) || !std::isfinite(b)) return false;
  const double step = std::abs(wrap_angle(b - a));
  return step > max_step && std::abs(step - kPi) < tolerance;
}

// Frames where upper arm and forearm of one side turn half a turn together (within a frame):
// the solver trading the twist between them while the elbow passes straight. Positions do not
// jump then, so neither label is a branch flip to undo: once the elbow bends again its hinge
// plane fixes the upper arm's twist, and the raw labels agree with the joint positions.
std::vector<uint8_t> arm_trades(const Labels& L, double max_step, double tolerance) {
  const int T = L.frames;
  std::vector<uint8_t> trade(size_t(T) * 2, 0);
  for (int side = 0; side < 2; ++side)
    for (int t = 1; t < T; ++t) {
      if (!half_turn_step(L, side, t, max_step, tolerance)) continue;
      for (int dt = -1; dt <= 1; ++dt)
        if (half_turn_step(L, 2 + side, t + dt, max_step, tolerance)) {
          trade[size_t(t) * 2 + side] = 1;
          trade[size_t(t + dt) * 2 + side] = 1;
        }
    }
  return trade;
}

}  // namespace

JumpReport repair_discontinuities(Labels& L, double fps, const DiscontinuityOptions& o) {
  JumpReport rep;
  const int T = L.frames;
  const double max_step = o.max_speed / fps;
  const int half = std::max(1, int(std::lround(o.mask_seconds * fps)));
  const std::vector<uint8_t> trade = arm_trades(L, max_step, o.flip_tolerance);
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
          const bool traded = l < 4 && trade[size_t(t) * 2 + size_t(l % 2)];
          if (traded) {
            ++J.trades;
            unrepaired.push_back(t);  // masked around, not shifted
          } else if (o.repair && std::abs(std::abs(raw_step) - kPi) < o.flip_tolerance) {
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

std::array<ArmBranch, 2> repair_arm_branches(Labels& L, double fps, const DiscontinuityOptions& o) {
  std::array<ArmBranch, 2> out{};
  const int T = L.frames;
  if (T == 0 || L.flexion.size() < size_t(T) * 4) return out;
  const int min_bent = std::max(1, int(std::lround(o.branch_min_bent_s * fps)));
  for (int side = 0; side < 2; ++side) {
    ArmBranch& b = out[size_t(side)];
    const int lu = side, lf = 2 + side;  // upperarm_l/r, forearm_l/r
    int bent = 0, n = 0;
    // cost of each candidate: sum over finite frames of wrap(u + su)^2 + wrap(f + sf)^2
    double c00 = 0, c0p = 0, cpp = 0;
    for (int t = 0; t < T; ++t) {
      const double u = L.twist[size_t(t) * kLimbs + lu], f = L.twist[size_t(t) * kLimbs + lf];
      if (!std::isfinite(u) || !std::isfinite(f)) continue;
      if (L.flexion[size_t(t) * 4 + side] >= o.branch_bent) ++bent;
      const double u0 = u * u, up = std::pow(wrap_angle(u + kPi), 2);
      const double f0 = f * f, fp = std::pow(wrap_angle(f + kPi), 2);
      c00 += u0 + f0;
      c0p += u0 + fp;
      cpp += up + fp;
      ++n;
    }
    if (n == 0) continue;
    b.bent = bent >= min_bent;
    b.cost_before = b.cost_after = c00 / n;
    double best = c00;
    if (c0p < best) best = c0p, b.upper = 0, b.fore = kPi;
    if (!b.bent && cpp < best) best = cpp, b.upper = kPi, b.fore = kPi;
    if (!(best < o.branch_gain * c00)) {
      b.upper = b.fore = 0;
      continue;
    }
    b.cost_after = best / n;
    for (int t = 0; t < T; ++t) {
      for (const auto& [l, sh] : {std::pair<int, double>{lu, b.upper}, {lf, b.fore}}) {
        if (sh == 0) continue;
        double& x = L.twist[size_t(t) * kLimbs + l];
        if (!std::isfinite(x)) continue;
        x = wrap_angle(x + sh);
        L.mask[size_t(t) * kLimbs + l] |= kMaskRepaired;
      }
      L.arm_total[size_t(t) * 2 + side] = wrap_angle(L.twist[size_t(t) * kLimbs + lu] + L.twist[size_t(t) * kLimbs + lf]);
    }
  }
  return out;
}

}  // namespace stickbot::data

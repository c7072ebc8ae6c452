#include "infer/runtime/safety_layer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace stickbot::infer {

SafetyLayer::SafetyLayer(const RobotModel& model, const SafetySettings& s, double dt)
    : model_(model),
      s_(s),
      dt_(dt),
      lo_(model.nq()),
      hi_(model.nq()),
      step_(model.nq()),
      prev_step_(Eigen::VectorXd::Zero(model.nq())) {
  const double inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < model.nq(); ++i) {
    const Joint& j = model.joints[size_t(i)];
    lo_[i] = j.bounded ? j.lower : -inf;
    hi_[i] = j.bounded ? j.upper : inf;
    if (lo_[i] > hi_[i]) lo_[i] = hi_[i] = 0.5 * (j.lower + j.upper);
    step_[i] = (j.velocity > 0 ? s.velocity_scale * j.velocity : s.default_velocity) * dt;
  }
  last_.q = Eigen::VectorXd::Zero(model.nq());
}

int SafetyLayer::apply(const IkState& proposal, IkState& command) {
  int changed = 0;
  const int n = model_.nq();
  const bool first = count_ == 0;
  // 1. the base: finite or the previous one
  Pose base = proposal.base;
  const bool base_ok = base.p.allFinite() && base.R.allFinite();
  if (!base_ok) {
    base = first ? Pose{} : last_.base;
    ++changed;
  } else if (!first) {
    const Eigen::Vector3d dp = base.p - last_.base.p;
    const double reach = s_.max_base_speed * dt_;
    if (dp.norm() > reach) {
      base.p = last_.base.p + dp * (reach / dp.norm());
      ++changed;
    }
    const Eigen::Quaterniond a(last_.base.R), b(Eigen::Quaterniond(base.R).normalized());
    const double angle = a.angularDistance(b), turn = s_.max_base_rate * dt_;
    if (angle > turn) {
      base.R = a.slerp(turn / angle, b).toRotationMatrix();
      ++changed;
    }
  }
  // 2-4. the joints, in place into command.q (proposal may alias command)
  for (int i = 0; i < n; ++i) {
    const double want = proposal.q.size() == n ? proposal.q[i] : NAN;
    double q = want;
    if (!std::isfinite(q)) q = first ? std::clamp(0.0, lo_[i], hi_[i]) : last_.q[i];
    if (!first) {
      const double prev = last_.q[i];
      double lo = -step_[i], hi = step_[i];
      if (s_.max_acceleration > 0 && count_ > 1) {
        const double a = s_.max_acceleration * dt_ * dt_;
        lo = std::max(lo, std::min(hi, prev_step_[i] - a));
        hi = std::min(hi, std::max(lo, prev_step_[i] + a));
      }
      // only a step beyond the bounds is replaced: prev + (q - prev) is not always q in floating
      // point, and an unclamped command must be the IK's value exactly (replay equivalence)
      const double step = q - prev;
      if (step > hi) q = prev + hi;
      else if (step < lo) q = prev + lo;
      q = std::clamp(q, lo_[i], hi_[i]);  // prev is inside: this only shortens the step
    } else {
      q = std::clamp(q, lo_[i], hi_[i]);
    }
    if (!(std::abs(q - want) <= 1e-12)) ++changed;
    command.q[i] = q;
  }
  if (!first)
    for (int i = 0; i < n; ++i) prev_step_[i] = command.q[i] - last_.q[i];
  else
    prev_step_.setZero();
  command.base = base;
  last_.base = base;
  last_.q = command.q;
  ++count_;
  return changed;
}

}  // namespace stickbot::infer

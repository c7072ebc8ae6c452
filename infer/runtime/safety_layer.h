// infer/runtime/safety_layer.h — the last stage before a command leaves the process: whatever
// the IK (or a bug, or a NaN) proposes, the command is inside the robot's limits.
//
// Contract (per command, relative to the previous command; dt = the command period):
//   1. non-finite proposals (NaN / inf anywhere) are replaced by the previous command;
//   2. acceleration: with max_acceleration > 0, the joint's step may differ from its previous
//      step by at most max_acceleration * dt^2 (it is the soft bound: it yields to 3 and 4);
//   3. velocity (hard): |q - q_prev| <= v_i * dt with v_i = velocity_scale x the URDF limit, or
//      default_velocity for joints the URDF gives none;
//   4. position (hard): lower_i <= q <= upper_i for bounded joints (the previous command is
//      inside, so clamping never undoes 3);
//   5. the floating base (not a joint command, but sent along) moves at most max_base_speed * dt
//      and turns at most max_base_rate * dt per command.
//   The first command has no previous one: it is only clamped into the position limits (and
//   the base passes). apply() returns how many values it had to change (beyond 1e-12).
//   Every command this layer returns satisfies 3 and 4 exactly (property-tested with 1e5
//   adversarial frames in tests/infer/test_runtime_safety.cpp). No allocation after construction.
#pragma once

#include <Eigen/Core>

#include "infer/ik/ik_solver.h"
#include "infer/robot/robot_model.h"

namespace stickbot::infer {

struct SafetySettings {
  double velocity_scale = 1.0;
  double default_velocity = 6.0;   // rad/s (m/s for prismatic joints) where the URDF has no limit
  double max_acceleration = 0;     // rad/s^2 (0: no acceleration clamp)
  double max_base_speed = 5.0;     // m/s
  double max_base_rate = 12.0;     // rad/s
};

class SafetyLayer {
 public:
  SafetyLayer(const RobotModel& model, const SafetySettings& settings, double dt);

  // `proposal` -> `command` (may alias). Returns the number of clamped values.
  int apply(const IkState& proposal, IkState& command);
  // The previous command (valid after the first apply()).
  const IkState& last() const { return last_; }
  bool started() const { return count_ > 0; }
  void restart() { count_ = 0; }

  double step_limit(int joint) const { return step_[joint]; }  // v_i * dt
  const Eigen::VectorXd& lower() const { return lo_; }
  const Eigen::VectorXd& upper() const { return hi_; }

 private:
  const RobotModel& model_;
  SafetySettings s_;
  double dt_;
  Eigen::VectorXd lo_, hi_, step_, prev_step_;
  IkState last_;
  long count_ = 0;
};

}  // namespace stickbot::infer

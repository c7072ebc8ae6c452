// infer/kinematics/forward_kinematics.h — world poses of every link.
//
//   forward_kinematics(model, data, base, q)
//     base: pose of the root link in the world (identity for a fixed base).
//     q:    model.nq() joint values (rad / m), URDF document order.
//   Fills data.link_pose (link -> world) and data.joint_axis_world. One topological pass, no
//   allocation. q must have model.nq() entries (checked with an assert only: hot path).
#pragma once

#include <Eigen/Core>

#include "infer/robot/robot_data.h"

namespace stickbot::infer {

void forward_kinematics(const RobotModel& model, RobotData& data, const Pose& base, const Eigen::VectorXd& q);

// The value a link's joint takes for configuration q (multiplier/offset applied for mimics).
inline double joint_value(const Link& l, const Eigen::VectorXd& q) {
  return l.q_index < 0 ? 0.0 : l.multiplier * q[l.q_index] + l.offset;
}

}  // namespace stickbot::infer

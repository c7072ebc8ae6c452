// infer/kinematics/center_of_mass.h — whole-body centre of mass and its Jacobian.
//
//   center_of_mass(model, data)        after forward_kinematics; fills data.com (world, m),
//                                      data.subtree_mass and data.subtree_moment.
//   com_jacobian(model, data, J)       after center_of_mass; J: 3 x nv, d com / dv. One
//                                      backward pass: column of joint j = a_j x (c_j - p_j) m_j / M
//                                      with c_j, m_j the CoM and mass of the subtree it moves.
// No allocation. A robot without mass gives com = root position and a zero Jacobian.
#pragma once

#include <Eigen/Core>

#include "infer/robot/robot_data.h"

namespace stickbot::infer {

void center_of_mass(const RobotModel& model, RobotData& data);
void com_jacobian(const RobotModel& model, const RobotData& data, Eigen::Ref<Eigen::MatrixXd> J);

}  // namespace stickbot::infer

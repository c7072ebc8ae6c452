// infer/kinematics/jacobian.h — analytic Jacobians of points and frames on links.
//
// Requires forward_kinematics on the same (base, q) first. Columns follow the velocity order
// of RobotModel (floating base linear, angular, then dq); rows are world-frame:
//   point_jacobian:  3 x nv, d(world position of `local_point` on `link`)/dv
//   frame_jacobian:  6 x nv, rows 0-2 as point_jacobian, rows 3-5 the world angular velocity
// A base perturbation v = (dp, w) moves the root as p += dp, R = exp([w]x) R (world frame), and
// a mimic joint adds multiplier * its column to its master's. J must already have the right
// shape (it is overwritten, never resized: no allocation).
#pragma once

#include <Eigen/Core>

#include "infer/robot/robot_data.h"

namespace stickbot::infer {

using Jacobian3 = Eigen::Ref<Eigen::Matrix<double, 3, Eigen::Dynamic>>;
using Jacobian6 = Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>>;

void point_jacobian(const RobotModel& model, const RobotData& data, int link, const Eigen::Vector3d& local_point,
                    Eigen::Ref<Eigen::MatrixXd> J);
void frame_jacobian(const RobotModel& model, const RobotData& data, int link, const Eigen::Vector3d& local_point,
                    Eigen::Ref<Eigen::MatrixXd> J);

}  // namespace stickbot::infer

// infer/kinematics/jacobian.h — analytic Jacobians of points and frames on links.
//
// Requires forward_kinematics on the same (base, q) first. Columns follow the velocity order
// of RobotModel (floating base linear, angular, then dq); rows are world-frame:
//   point_jacobian:  3 x nv, d(world position of `local_point` on `link`)/dv
//   frame_jacobian:  6 x nv, rows 0-2 as point_jacobian, rows 3-5 the world angular velocity
// A base perturbation v = (dp, w) moves the root as p += dp, R = exp([w]x) R (world frame), and
// a mimic joint adds multiplier * its column to its master's. J must already have the right
// shape (it is overwritten, never resized: no allocation).
//
// compact_jacobian: the same Jacobian restricted to the columns it can be non-zero in — the
// floating base's 6 and one per joint variable on the link's support path (a G1 wrist: 16 of
// 35). Sums of J^T W J over many tasks (the IK's normal equations) then cost O(k^2) per task
// instead of a dense nv x nv product. out.index[j] is the velocity index of compact column j
// (unique: a mimic joint's column is added to its master's), out.J.leftCols(out.cols) the
// values (rows 0-2 linear; rows 3-5 angular, only filled when `angular`). CompactJacobian is
// sized for the model once; compact_jacobian does not allocate.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "infer/robot/robot_data.h"

namespace stickbot::infer {

using Jacobian3 = Eigen::Ref<Eigen::Matrix<double, 3, Eigen::Dynamic>>;
using Jacobian6 = Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>>;

void point_jacobian(const RobotModel& model, const RobotData& data, int link, const Eigen::Vector3d& local_point,
                    Eigen::Ref<Eigen::MatrixXd> J);
void frame_jacobian(const RobotModel& model, const RobotData& data, int link, const Eigen::Vector3d& local_point,
                    Eigen::Ref<Eigen::MatrixXd> J);

// The floating base's 6 columns (J.leftCols(6), overwritten) of the Jacobian of world point x
// with the root at p0: rows 0-2 linear, rows 3-5 angular when `angular` (J has 6 rows then).
void floating_base_columns(const Eigen::Vector3d& x, const Eigen::Vector3d& p0, bool angular, Eigen::Ref<Eigen::MatrixXd> J);

struct CompactJacobian {
  explicit CompactJacobian(const RobotModel& model) : index(model.nv(), -1), J(6, model.nv()) {}
  int cols = 0;
  std::vector<int> index;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J;
};

void compact_jacobian(const RobotModel& model, const RobotData& data, int link, const Eigen::Vector3d& local_point,
                      bool angular, CompactJacobian& out);

}  // namespace stickbot::infer

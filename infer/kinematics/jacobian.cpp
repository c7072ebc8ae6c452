#include "infer/kinematics/jacobian.h"

#include <cassert>

namespace stickbot::infer {

namespace {

// Adds support link s's joint column at world point x to col (a mimic's multiplier included).
template <class C>
void add_joint_column(const RobotModel& model, const RobotData& data, int s, const Eigen::Vector3d& x, bool angular, C&& col) {
  const Link& l = model.links[s];
  const Eigen::Vector3d& a = data.joint_axis_world[s];
  if (l.type == JointType::Prismatic) {
    col.template head<3>() += l.multiplier * a;
  } else {
    col.template head<3>() += l.multiplier * a.cross(x - data.link_pose[s].p);
    if (angular) col.template segment<3>(3) += l.multiplier * a;
  }
}

// rows 0-2 (always) and, when `angular`, rows 3-5.
void fill(const RobotModel& model, const RobotData& data, int link, const Eigen::Vector3d& local_point,
          Eigen::Ref<Eigen::MatrixXd> J, bool angular) {
  assert(J.cols() == model.nv());
  J.setZero();
  const Eigen::Vector3d x = data.link_pose[link].act(local_point);
  const int b = model.base_dofs();
  if (b) floating_base_columns(x, data.link_pose[0].p, angular, J);
  for (const int* s = model.support_begin(link); s != model.support_end(link); ++s)
    add_joint_column(model, data, *s, x, angular, J.col(b + model.links[*s].q_index));
}

}  // namespace

void floating_base_columns(const Eigen::Vector3d& x, const Eigen::Vector3d& p0, bool angular, Eigen::Ref<Eigen::MatrixXd> J) {
  assert(J.cols() >= 6 && J.rows() >= (angular ? 6 : 3));
  const Eigen::Vector3d r = x - p0;
  J.leftCols<6>().setZero();
  J.block<3, 3>(0, 0).setIdentity();
  // d x / d w = w x r  =>  -[r]x
  J(0, 4) = r.z();
  J(0, 5) = -r.y();
  J(1, 3) = -r.z();
  J(1, 5) = r.x();
  J(2, 3) = r.y();
  J(2, 4) = -r.x();
  if (angular) J.block<3, 3>(3, 3).setIdentity();
}

void point_jacobian(const RobotModel& model, const RobotData& data, int link, const Eigen::Vector3d& local_point,
                    Eigen::Ref<Eigen::MatrixXd> J) {
  assert(J.rows() == 3);
  fill(model, data, link, local_point, J, false);
}

void frame_jacobian(const RobotModel& model, const RobotData& data, int link, const Eigen::Vector3d& local_point,
                    Eigen::Ref<Eigen::MatrixXd> J) {
  assert(J.rows() == 6);
  fill(model, data, link, local_point, J, true);
}

void compact_jacobian(const RobotModel& model, const RobotData& data, int link, const Eigen::Vector3d& local_point,
                      bool angular, CompactJacobian& out) {
  assert(int(out.index.size()) == model.nv() && out.J.cols() == model.nv());
  const Eigen::Vector3d x = data.link_pose[link].act(local_point);
  const int b = model.base_dofs();
  int k = 0;
  if (b) {
    floating_base_columns(x, data.link_pose[0].p, angular, out.J);
    for (; k < 6; ++k) out.index[k] = k;
  }
  for (const int* s = model.support_begin(link); s != model.support_end(link); ++s) {
    const int c = b + model.links[*s].q_index;
    int j = b;  // a mimic joint shares its master's column (a short search: paths are short)
    while (j < k && out.index[j] != c) ++j;
    if (j == k) {
      out.index[k++] = c;
      out.J.col(j).setZero();
    }
    add_joint_column(model, data, *s, x, angular, out.J.col(j));
  }
  out.cols = k;
}

}  // namespace stickbot::infer

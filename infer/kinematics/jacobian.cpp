#include "infer/kinematics/jacobian.h"

#include <cassert>

namespace stickbot::infer {

namespace {

// rows 0-2 (always) and, when `angular`, rows 3-5.
void fill(const RobotModel& model, const RobotData& data, int link, const Eigen::Vector3d& local_point,
          Eigen::Ref<Eigen::MatrixXd> J, bool angular) {
  assert(J.cols() == model.nv());
  J.setZero();
  const Eigen::Vector3d x = data.link_pose[link].act(local_point);
  const int b = model.base_dofs();
  if (b) {
    const Eigen::Vector3d r = x - data.link_pose[0].p;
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
  for (const int* s = model.support_begin(link); s != model.support_end(link); ++s) {
    const Link& l = model.links[*s];
    const Eigen::Vector3d& a = data.joint_axis_world[*s];
    const int c = b + l.q_index;
    if (l.type == JointType::Prismatic) {
      J.col(c).head<3>() += l.multiplier * a;
    } else {
      J.col(c).head<3>() += l.multiplier * a.cross(x - data.link_pose[*s].p);
      if (angular) J.col(c).segment<3>(3) += l.multiplier * a;
    }
  }
}

}  // namespace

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
    const Eigen::Vector3d r = x - data.link_pose[0].p;
    out.J.leftCols<6>().setZero();
    out.J.block<3, 3>(0, 0).setIdentity();
    out.J(0, 4) = r.z();
    out.J(0, 5) = -r.y();
    out.J(1, 3) = -r.z();
    out.J(1, 5) = r.x();
    out.J(2, 3) = r.y();
    out.J(2, 4) = -r.x();
    if (angular) out.J.block<3, 3>(3, 3).setIdentity();
    for (; k < 6; ++k) out.index[k] = k;
  }
  for (const int* s = model.support_begin(link); s != model.support_end(link); ++s) {
    const Link& l = model.links[*s];
    const int c = b + l.q_index;
    int j = b;  // a mimic joint shares its master's column (a short search: paths are short)
    while (j < k && out.index[j] != c) ++j;
    if (j == k) {
      out.index[k++] = c;
      out.J.col(j).setZero();
    }
    const Eigen::Vector3d& a = data.joint_axis_world[*s];
    if (l.type == JointType::Prismatic) {
      out.J.col(j).head<3>() += l.multiplier * a;
    } else {
      out.J.col(j).head<3>() += l.multiplier * a.cross(x - data.link_pose[*s].p);
      if (angular) out.J.col(j).segment<3>(3) += l.multiplier * a;
    }
  }
  out.cols = k;
}

}  // namespace stickbot::infer

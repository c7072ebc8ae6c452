#include "infer/kinematics/center_of_mass.h"

#include <cassert>

#include "infer/kinematics/jacobian.h"

namespace stickbot::infer {

void center_of_mass(const RobotModel& model, RobotData& data) {
  const int n = int(model.links.size());
  for (int i = 0; i < n; ++i) {
    const Link& l = model.links[i];
    data.subtree_mass[i] = l.mass;
    data.subtree_moment[i] = l.mass * data.link_pose[i].act(l.com);
  }
  for (int i = n - 1; i > 0; --i) {
    const int p = model.links[i].parent;
    data.subtree_mass[p] += data.subtree_mass[i];
    data.subtree_moment[p] += data.subtree_moment[i];
  }
  const double M = data.subtree_mass[0];
  data.com = M > 0 ? Eigen::Vector3d(data.subtree_moment[0] / M) : data.link_pose[0].p;
}

void com_jacobian(const RobotModel& model, const RobotData& data, Eigen::Ref<Eigen::MatrixXd> J) {
  assert(J.rows() == 3 && J.cols() == model.nv());
  J.setZero();
  const double M = data.subtree_mass[0];
  if (M <= 0) return;
  const int b = model.base_dofs();
  if (b) floating_base_columns(data.com, data.link_pose[0].p, false, J);  // the CoM moves with the base as a point
  for (int i = 1; i < int(model.links.size()); ++i) {
    const Link& l = model.links[i];
    if (l.q_index < 0 || data.subtree_mass[i] <= 0) continue;
    const Eigen::Vector3d& a = data.joint_axis_world[i];
    const int c = b + l.q_index;
    if (l.type == JointType::Prismatic) {
      J.col(c) += (l.multiplier * data.subtree_mass[i] / M) * a;
    } else {
      // sum_k m_k a x (x_k - p) = a x (moment - m p)
      const Eigen::Vector3d v = data.subtree_moment[i] - data.subtree_mass[i] * data.link_pose[i].p;
      J.col(c) += (l.multiplier / M) * a.cross(v);
    }
  }
}

}  // namespace stickbot::infer

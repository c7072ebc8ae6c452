#include "infer/kinematics/forward_kinematics.h"

#include <Eigen/Geometry>
#include <cassert>

namespace stickbot::infer {

void forward_kinematics(const RobotModel& model, RobotData& data, const Pose& base, const Eigen::VectorXd& q) {
  assert(q.size() == model.nq());
  const size_t n = model.links.size();
  data.link_pose[0] = base;
  data.joint_axis_world[0].setZero();
  for (size_t i = 1; i < n; ++i) {
    const Link& l = model.links[i];
    const Pose& parent = data.link_pose[l.parent];
    Pose& out = data.link_pose[i];
    // joint frame in the world
    out.R.noalias() = parent.R * l.origin.R;
    out.p = parent.R * l.origin.p + parent.p;
    switch (l.type) {
      case JointType::Revolute:
      case JointType::Continuous: {
        const double a = joint_value(l, q);
        data.joint_axis_world[i].noalias() = out.R * l.axis;
        out.R = out.R * Eigen::AngleAxisd(a, l.axis).toRotationMatrix();
        break;
      }
      case JointType::Prismatic: {
        const double d = joint_value(l, q);
        data.joint_axis_world[i].noalias() = out.R * l.axis;
        out.p += d * data.joint_axis_world[i];
        break;
      }
      default: data.joint_axis_world[i].setZero(); break;
    }
  }
}

}  // namespace stickbot::infer

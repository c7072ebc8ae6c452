// infer/robot/robot_data.h — the per-thread mutable workspace for one RobotModel: link poses,
// joint axes, centre of mass. Sized once by the constructor; the kinematics functions then
// never allocate. One RobotData per thread; a RobotModel can be shared by any number of them.
#pragma once

#include <vector>

#include "infer/robot/robot_model.h"

namespace stickbot::infer {

struct RobotData {
  explicit RobotData(const RobotModel& model)
      : link_pose(model.links.size()), joint_axis_world(model.links.size(), Eigen::Vector3d::Zero()),
        subtree_mass(model.links.size(), 0.0), subtree_moment(model.links.size(), Eigen::Vector3d::Zero()) {}

  // Filled by forward_kinematics (infer/kinematics/forward_kinematics.h).
  std::vector<Pose> link_pose;                  // link frame -> world
  std::vector<Eigen::Vector3d> joint_axis_world;  // world axis of each link's joint (0 for fixed)
  // Filled by center_of_mass (infer/kinematics/center_of_mass.h).
  std::vector<double> subtree_mass;             // mass of the link and all its descendants
  std::vector<Eigen::Vector3d> subtree_moment;  // sum of m_i * com_i (world) over the subtree
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
};

}  // namespace stickbot::infer

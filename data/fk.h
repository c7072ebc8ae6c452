// data/fk.h — forward kinematics of a Motion on a Skeleton, all joints over all frames.
//
// Contract
//   forward_kinematics(skel, motion) -> Poses with position[t * J + j] (world, metres) and
//   rotation[t * J + j] (joint frame -> world). G_root = R_root, p_root = root_translation;
//   G_j = G_parent * R_j, p_j = p_parent + G_parent * offset_j (or joint_translation).
//   Frames are independent and computed in parallel (OpenMP); no allocation inside the frame loop.
//   rest_pose(skel) is the single frame with identity rotations and the root at the origin.
#pragma once

#include <vector>

#include "data/skeleton.h"

namespace stickbot::data {

struct Poses {
  int frames = 0, joints = 0;
  std::vector<Eigen::Vector3d> position;
  std::vector<Eigen::Matrix3d> rotation;
  const Eigen::Vector3d& pos(int t, int j) const { return position[size_t(t) * joints + j]; }
  const Eigen::Matrix3d& rot(int t, int j) const { return rotation[size_t(t) * joints + j]; }
};

Poses forward_kinematics(const Skeleton& skel, const Motion& motion);
// Same, into an existing Poses (reuses its storage when the size matches).
void forward_kinematics(const Skeleton& skel, const Motion& motion, Poses& out);
Poses rest_pose(const Skeleton& skel);

}  // namespace stickbot::data

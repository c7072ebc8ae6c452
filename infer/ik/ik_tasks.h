// infer/ik/ik_tasks.h — what one IK frame asks of the robot. Built once per retargeting setup
// (sizes fixed), with targets rewritten every frame: no allocation per frame.
//
// All targets are in the world frame (metres, z up). Weights are dimensionless multipliers of
// squared errors in metres (positions) or of the squared chord length between unit vectors
// (directions, ~ squared angle in radians for small errors).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace stickbot::infer {

// A point fixed on a link (local, link frame) should be at `target`.
struct PositionTask {
  std::string name;   // for metrics ("rwrist", "l_elbow", ...)
  int link = -1;
  Eigen::Vector3d local = Eigen::Vector3d::Zero();
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  double weight = 1;
  bool active = true;  // false: skip this frame (keypoint missing)
};

// A unit vector fixed on a link (local axis, link frame) should point along `target` (unit,
// world): segment directions, hand/foot/head orientation, limb twist references.
struct DirectionTask {
  std::string name;
  int link = -1;
  Eigen::Vector3d local_axis = Eigen::Vector3d::UnitX();
  Eigen::Vector3d target = Eigen::Vector3d::UnitX();
  double weight = 1;
  bool active = true;
};

// A foot (or other support) link: when `in_contact`, its sole points stay where they touched
// down (no sliding) and on the floor; always, no sole point goes below the floor.
struct ContactTask {
  std::string name;
  int link = -1;
  std::vector<Eigen::Vector3d> sole_points;  // link frame, the corners of the sole
  bool in_contact = false;
  // Share of support this foot gives to the balance polygon while in contact: 1 full, 0 none
  // (held, but the CoM must already be over the other feet: set ahead of a lift-off).
  double support = 1;
  // Internal to the solver: where each sole point touched down (world; z = floor). Sized like
  // sole_points at setup.
  std::vector<Eigen::Vector3d> anchors;
  bool anchored = false;
};

struct IkTasks {
  std::vector<PositionTask> positions;
  std::vector<DirectionTask> directions;
  std::vector<ContactTask> contacts;
  // Posture regularisation: weight_i * (q_i - posture_i)^2, and locked joints (held at posture).
  Eigen::VectorXd posture;          // nq
  Eigen::VectorXd posture_weight;   // nq
  std::vector<char> locked;         // nq, 1 = held at posture (bounds collapse)
  double floor_z = 0;  // world height of the floor (m)
};

}  // namespace stickbot::infer

// infer/robot/robot_model.h — the immutable kinematic and inertial description of a robot
// (Pinocchio-style: RobotModel never changes after loading; per-thread mutable state lives in
// RobotData, infer/robot/robot_data.h).
//
// Contract
//   * Links are stored in topological order (a link's parent has a smaller index), so forward
//     kinematics is one pass from index 0 (the root link) upwards.
//   * Each non-root link hangs from its parent by the URDF joint of the same entry: a fixed
//     origin transform (parent frame -> joint frame, metres/radians), then the joint motion
//     about/along `axis` (unit, joint frame).
//   * The configuration q has one entry per *independent* movable joint (revolute, continuous,
//     prismatic; mimic joints excluded) in URDF document order — the order Unitree, BeyondMimic
//     and KDL users expect. A mimic joint moves by multiplier*q[master]+offset.
//   * Velocity space: v = [base (6, only with a floating base): linear then angular, world
//     frame ; dq (nq)]. Jacobian columns follow this order; nv() = 6*floating + nq.
//   * Units: metres, radians, kilograms, seconds.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace stickbot::infer {

enum class JointType { Root, Fixed, Revolute, Continuous, Prismatic };

const char* joint_type_name(JointType t);

// A rigid placement: x_parent = R * x_child + p.
struct Pose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Pose operator*(const Pose& o) const { return {R * o.R, R * o.p + p}; }
  Eigen::Vector3d act(const Eigen::Vector3d& x) const { return R * x + p; }
};

struct Link {
  std::string name;
  int parent = -1;              // link index, -1 for the root
  std::string joint_name;       // URDF joint from the parent ("" for the root)
  JointType type = JointType::Root;
  Pose origin;                  // parent link frame -> joint frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  int q_index = -1;             // -1 for fixed/root; the master's index for a mimic joint
  double multiplier = 1, offset = 0;  // joint value = multiplier * q[q_index] + offset
  bool mimic = false;
  double mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  // centre of mass, link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about com, link frame
};

// One independent movable joint (an entry of q).
struct Joint {
  std::string name;
  JointType type = JointType::Revolute;
  int link = -1;                // the child link it moves
  bool bounded = true;          // false for continuous joints
  double lower = 0, upper = 0;  // position limits (rad or m)
  double velocity = 0;          // |dq/dt| limit; 0 = none given
  double effort = 0;
};

struct MimicJoint {
  std::string name, master;
  double multiplier = 1, offset = 0;
};

class RobotModel {
 public:
  std::string name;        // URDF robot name
  std::string source;      // file it came from (for messages)
  std::vector<Link> links;
  std::vector<Joint> joints;  // = q order
  std::vector<MimicJoint> mimics;
  bool floating_base = false;

  int nq() const { return int(joints.size()); }
  int nv() const { return (floating_base ? 6 : 0) + nq(); }
  int base_dofs() const { return floating_base ? 6 : 0; }
  double total_mass() const { return total_mass_; }

  // -1 when absent.
  int link_index(const std::string& name) const;
  int joint_index(const std::string& name) const;
  // Throws std::invalid_argument naming the robot file and the missing link/joint.
  int require_link(const std::string& name) const;
  int require_joint(const std::string& name) const;

  // Links with a movable joint between the root and `link` (inclusive), root-most first.
  const int* support_begin(int link) const { return support_.data() + support_start_[link]; }
  const int* support_end(int link) const { return support_.data() + support_start_[link + 1]; }
  bool is_ancestor(int ancestor, int link) const;  // ancestor == link counts

  // Middle of the position range for bounded joints, 0 otherwise, clamped into the limits.
  Eigen::VectorXd neutral_configuration() const;

  // Computes the derived tables (supports, total mass). Called by the loaders after filling in
  // links/joints; throws std::invalid_argument when the topology is not a valid tree in order.
  void finalize();

 private:
  std::vector<int> support_, support_start_;
  double total_mass_ = 0;
};

}  // namespace stickbot::infer

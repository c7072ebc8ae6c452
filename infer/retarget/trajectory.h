// infer/retarget/trajectory.h — a robot joint trajectory and the per-frame record of what the
// retargeter asked for (targets, contacts), which the metrics and the offline solve use.
//
//   base[t]      root link pose in the world (identity for fixed-base robots), metres
//   q(:, t)      joint values, RobotModel q order (URDF document order), rad / m
//   fps          frames per second
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "infer/robot/robot_model.h"

namespace stickbot::infer {

struct Trajectory {
  double fps = 30;
  std::vector<std::string> joint_names;
  std::vector<Pose> base;
  Eigen::MatrixXd q;  // nq x frames
  int frames() const { return int(base.size()); }
};

struct RetargetRecord {
  int positions = 0, directions = 0, contacts = 0;
  std::vector<Eigen::Vector3d> position_target;  // frames * positions
  std::vector<char> position_active;             // frames * positions
  std::vector<Eigen::Vector3d> direction_target; // frames * directions (zero = inactive)
  std::vector<char> in_contact;                  // frames * contacts
  std::vector<Eigen::Vector3d> anchors;          // frames * contacts * max_sole (world; valid when in contact)
  int max_sole = 0;
  Eigen::Vector3d root_target_at(int t) const { return root_target[t]; }
  std::vector<Eigen::Vector3d> root_target;      // frames
  std::vector<double> solve_us;                  // per frame solve time (wall clock), microseconds
  std::vector<double> solve_cpu_us;              // the same in this thread's CPU time (excludes preemption)
  std::vector<double> com_margin;                // per frame signed CoM margin (m), NaN when no support
  std::vector<char> balance_active;
};

}  // namespace stickbot::infer

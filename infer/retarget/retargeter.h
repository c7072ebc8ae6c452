// infer/retarget/retargeter.h — human keypoints in, robot joint trajectory out.
//
// Retargeter is the per-frame engine (what a real-time runtime calls): construct once with a
// robot, a bound map and the input's keypoint/twist names; calibrate() on a standing frame;
// then step() per frame with that frame's keypoints (names order, metres, z up) and twists
// (radians or nullptr). step() builds the IK tasks (scaled position targets, direction targets,
// foot contacts detected from the human feet's height and speed) and runs IkSolver warm-started
// from `state`; it does not allocate. Contacts: a robot foot lifts only after the human's has been
// up for the map's lift_debounce_s; a map may split a foot into parts (several contacts on one
// link, e.g. heel and toe, each with its own keypoint) so a raised heel follows the human, but a
// foot that stands alone is flat (all its parts down).
//
// step() with a `support` array (one value in [0, 1] per map contact, or nullptr = all 1) tells
// the balance constraint how much each foot in contact still supports: a caller that can look
// ahead (a buffered runtime, retarget_sequence) lowers it to 0 over the frames before the foot
// lifts, so the CoM is over the other foot when it does. detect_contacts() is step()'s per-frame
// foot contact rule (before the debounce and the flat single support), for such a look-ahead.
//
// retarget_sequence() runs a whole HumanMotion (validated, resampled to options.fps) and, with
// options.offline, refines it with the whole-sequence solve (infer/ik/offline_solver.h).
#pragma once

#include <vector>

#include "infer/ik/ik_solver.h"
#include "infer/retarget/human_motion.h"
#include "infer/retarget/human_scaler.h"
#include "infer/retarget/retarget_map.h"
#include "infer/retarget/trajectory.h"

namespace stickbot::infer {

struct RetargetOptions {
  double fps = 30;
  int calibration_frame = 0;
  bool offline = false;
  int offline_iterations = 10;
  // Offline smoothing weights: on 15 HDM05 clips to the G1 they lower the mean joint jerk
  // 2.8-6.4x against per-frame solving at <= +7% keypoint error (scripts/retarget_goals.sh).
  double offline_velocity_weight = 0.01;       // per (rad/frame)^2
  double offline_acceleration_weight = 0.003;  // per (rad/frame^2)^2
  double offline_jerk_weight = 0.07;           // per (rad/frame^3)^2
  double offline_velocity_limit_weight = 10;   // per (rad/frame)^2 beyond the velocity limit
  bool balance_override = false, balance = false;  // override the map's balance setting
  double lift_lookahead_s = 0;  // weight shifted off a foot over this long before it lifts (0: off; HDM05: costs tracking, see retargeter.h)
};

class Retargeter {
 public:
  Retargeter(const RobotModel& model, const RetargetMap& map, const std::vector<std::string>& keypoint_names,
             const std::vector<std::string>& twist_names, double fps);

  void calibrate(const Eigen::Vector3d* keypoints);
  // The rest pose placed under the calibration frame's root target: a good first warm start.
  IkState initial_state() const;
  IkReport step(const Eigen::Vector3d* keypoints, const double* twists, IkState& state);
  IkReport step(const Eigen::Vector3d* keypoints, const double* twists, IkState& state, const double* support);
  // Foot contact flags (one per map contact) as step() decides them, from this frame's keypoints
  // and the previous frame's (nullptr on the first frame). Needs calibrate() first.
  void detect_contacts(const Eigen::Vector3d* keypoints, const Eigen::Vector3d* previous, char* in_contact) const;

  const IkTasks& tasks() const { return tasks_; }
  const Eigen::Vector3d& root_target() const { return root_target_; }
  IkSolver& solver() { return solver_; }
  const HumanScaler& scaler() const { return scaler_; }
  const RetargetMap& map() const { return map_; }

 private:
  const RobotModel& model_;
  const RetargetMap& map_;
  HumanScaler scaler_;
  IkSolver solver_;
  IkTasks tasks_;
  Eigen::VectorXd rest_q_;
  Eigen::Vector3d foot_centre(const Eigen::Vector3d* keypoints, size_t contact, double& lowest) const;
  std::vector<Eigen::Vector3d> pos_targets_, dir_targets_, prev_foot_;
  std::vector<double> foot_ref_z_;
  void flat_single_support();
  std::vector<char> human_down_;  // per contact, this frame: down (the human's rule, debounced, flat single support)
  std::vector<int> up_frames_;    // per contact: frames the human's foot has been up
  int debounce_frames_ = 0;
  std::vector<int> contact_position_;  // per contact: the map position on its link (its touchdown target), -1 = none
  Eigen::Vector3d root_target_ = Eigen::Vector3d::Zero();
  int root_task_ = -1;
  bool have_prev_ = false;
  double dt_;
};

struct RetargetResult {
  Trajectory trajectory;
  RetargetRecord record;
  double seconds = 0;  // wall time of the solve (per-frame + offline)
};

RetargetResult retarget_sequence(const RobotModel& model, const RetargetMap& map, const HumanMotion& motion,
                                 const RetargetOptions& options);

// The map's posture values (others 0), clamped into the joint limits.
Eigen::VectorXd map_rest_configuration(const RobotModel& model, const RetargetMap& map);

}  // namespace stickbot::infer

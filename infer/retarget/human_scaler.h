// infer/retarget/human_scaler.h — turns one frame of human keypoints into robot-sized targets.
//
// Calibration (one frame, the human standing; frame 0 by default):
//   * heading: the human's facing direction (from the hips, else the shoulders) is turned to the
//     robot's +x and the root's floor point moved to the world origin; the floor is the lowest
//     contact keypoint of that frame.
//   * scale factors by mode (Scaling):
//       per_limb       every mapped segment (keypoint -> its nearest mapped ancestor) gets
//                      robot length / human length, as the Pepper thesis calibrates segment
//                      lengths; the root moves by the ratio of root heights (legs)
//       height         one factor: robot height / human height (Toro study, GMR)
//       shoulder_width one factor: robot shoulder width / human shoulder width
//       none           1
//   * feet on the floor (floating base with contacts): segment scaling keeps lengths, not
//     heights — a human standing with bent knees or spread feet has scaled feet above the
//     robot's straight-legged rest feet, which the robot can only meet by dropping its feet off
//     the ground or not at all. The root target is lowered (or raised) so that the lowest scaled
//     foot of the calibration frame is at the height of the robot's rest foot: the robot then
//     stands as the human does (knees bent alike) and keeps that reserve to rise on.
// Per frame (targets()): floating base — root target = robot rest root + s_root (h_root -
// h_root,calib) in the aligned world; targets are chained from the root target down the
// keypoint tree, each human segment vector scaled by its factor. Fixed base — the human is
// expressed in its own per-frame pelvis heading frame (the G1 teleoperation report's pelvis
// frame) and hung from the robot root's rest position. Direction targets use the aligned
// (unscaled) human vectors. A direction that names a limb "twist" takes, when the input carries
// twists and lacks the direction's own keypoints (no thumbs), the limb's reference perpendicular
// rebuilt from the limb chain's keypoints and twists (infer/retarget/limb_twist.h: the data
// layer's swing-twist convention); with its keypoints present the keypoints decide and the twist
// is not added on top (they already show the roll). No allocation after construction.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "infer/retarget/human_motion.h"
#include "infer/retarget/retarget_map.h"
#include "infer/robot/robot_data.h"

namespace stickbot::infer {

class HumanScaler {
 public:
  // map must be bound to model; keypoint_names are the input's. Throws std::invalid_argument
  // naming a required keypoint that the input lacks.
  HumanScaler(const RobotModel& model, const RetargetMap& map, const std::vector<std::string>& keypoint_names,
              const Eigen::VectorXd& rest_q);

  // Binds the map's "twist" names to the input's limbs (call when the input has twists).
  void set_twist_names(const std::vector<std::string>& twist_names);
  void calibrate(const Eigen::Vector3d* keypoints);
  // out_positions: one per map position (inactive ones untouched), out_directions: one unit
  // vector per map direction; twists: per input limb or nullptr.
  void targets(const Eigen::Vector3d* keypoints, const double* twists, Eigen::Vector3d* out_positions,
               Eigen::Vector3d* out_directions, Eigen::Vector3d& out_root) const;
  // Human keypoints in the aligned world (rotated/translated, unscaled), for contact detection.
  Eigen::Vector3d aligned(const Eigen::Vector3d& p) const { return align_R_ * p + align_t_; }

  bool position_active(int i) const { return pos_keypoint_[i] >= 0; }
  bool direction_active(int i) const { return dir_from_[i] >= 0 || dir_limb_[i] >= 0; }
  const Pose& rest_base() const { return rest_base_; }
  double root_scale() const { return root_scale_; }
  // Height added to the root target so the calibration frame's scaled feet stand on the robot's
  // floor (floating base with contacts; 0 otherwise).
  double root_shift() const { return root_shift_; }
  const std::vector<double>& segment_scales() const { return scale_; }
  double human_floor() const { return floor_; }
  const std::vector<std::vector<int>>& contact_keypoints() const { return contact_kp_; }

 private:
  const RobotModel& model_;
  const RetargetMap& map_;
  int root_kp_ = -1, lhip_ = -1, rhip_ = -1, lsho_ = -1, rsho_ = -1;
  std::vector<int> pos_keypoint_, pos_parent_;  // parent: map position index, -1 = root
  std::vector<int> order_;                      // map positions, parents first
  std::vector<int> dir_from_, dir_to_, dir_ofrom_, dir_oto_, dir_twist_;
  std::vector<int> dir_limb_;                   // twist limb whose rebuilt frame may drive it, -1 = none
  int limb_from_[8], limb_to_[8], limb_twist_[8];  // per twist limb: keypoints, input twist (-1 = 0 rad)
  bool limb_chain_ok(int limb) const;
  Eigen::Matrix3d limb_frame_of(const Eigen::Vector3d* k, const double* twists, int limb) const;
  bool uses_twist(int i, bool have_twists) const {
    return have_twists && dir_limb_[i] >= 0 && dir_from_[i] < 0;
  }
  std::vector<std::vector<int>> contact_kp_;    // per map contact, the input keypoints present
  std::vector<double> scale_;
  std::vector<Eigen::Vector3d> robot_point_;    // rest-pose robot points of map positions
  Eigen::Vector3d robot_root_ = Eigen::Vector3d::Zero();
  Pose rest_base_;
  Eigen::Matrix3d align_R_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d align_t_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d human_root_calib_ = Eigen::Vector3d::Zero();
  double root_scale_ = 1, floor_ = 0, root_shift_ = 0;
  mutable std::vector<Eigen::Vector3d> work_;
  std::vector<Eigen::Vector3d> work_pos_, work_dir_;  // calibration only
  Eigen::Matrix3d heading(const Eigen::Vector3d* k) const;  // rotation taking the human's facing to +x
  // Human body frames (columns x forward, y left, z up) in the given rotation R of the input;
  // identity when the keypoints are missing.
  Eigen::Matrix3d body_frame(const Eigen::Vector3d* k, const Eigen::Matrix3d& R, bool chest) const;
  int chest_ = -1, neck_ = -1;
  Eigen::Matrix3d pelvis_calib_ = Eigen::Matrix3d::Identity(), chest_calib_ = Eigen::Matrix3d::Identity();
  std::vector<Eigen::Vector3d> rigid_offset_;  // robot rest offset from the parent's point
};

}  // namespace stickbot::infer

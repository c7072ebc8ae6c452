// infer/retarget/limb_twist.h — limb roll from twist angles in the data layer's convention, for
// inputs whose keypoints cannot show it (no thumbs, no toes) but whose twists a rotation model
// predicts (train/model_runtime.h, task rot / rot2d).
//
// Convention (data/labels.h, SwingTwist): the twist of a limb is its rotation about its own long
// axis relative to its parent segment, zero at the skeleton's rest pose — the Acclaim T-pose of
// HDM05 and the motion generator: arms out sideways with the palms down (thumbs forward), legs
// straight down with the knees and toes forward. With the rest-pose body frame B (x forward,
// y left, z up; HumanScaler's body frames) the limb frame is rebuilt as the labels decompose it:
//
//   G_limb = P * S(a0 -> P^T u) * T(theta, a0)
//
// P: the parent's rotation since rest (the chest frame for the upper arms — the clavicle is
// taken as rigid on it —, the pelvis frame for the thighs, the rebuilt upper arm / thigh frame
// for the forearms / shanks); u: the limb's direction now (keypoints); a0: its rest direction in
// B (+y left arm, -y right arm, -z legs); S: the shortest rotation between two directions (the
// label's swing); T: the rotation by theta about a0. The limb's reference perpendicular is B's
// forward axis at rest; G_limb * (1, 0, 0) is where it points now: the thumb side of a forearm,
// the toe side of a shank, the knee side of a thigh. It is perpendicular to u.
//
// Checked end to end on HDM05 (tests/infer/test_limb_twist.cpp): the rebuilt forearm frame is
// the source skeleton's wrist bone since rest (to 0.1 degree with the true parents), and the G1
// driven by the labels alone keeps its forearm roll within 2-11 degrees of it. HDM05's thumb
// keypoints are not that truth: its hands are flexed at the wrist, and the thumb shows flexion
// as well as roll.
//
// Twist names (HumanMotion::twist_names): l_upperarm, r_upperarm, l_forearm, r_forearm,
// l_thigh, r_thigh, l_shank, r_shank (the order of data::kLimbNames, side first).
// Nothing here allocates.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

namespace stickbot::infer {

constexpr int kTwistLimbs = 8;
extern const std::array<const char*, kTwistLimbs> kTwistLimbNames;  // l_upperarm, r_upperarm, l_forearm, ...

struct TwistLimb {
  const char* from;   // canonical keypoints of the limb's long axis
  const char* to;
  int parent_limb;    // index in kTwistLimbNames, -1: the body frame (chest for arms, pelvis for legs)
  bool chest;         // parent body frame: chest (arms) or pelvis (legs)
  Eigen::Vector3d rest_axis;  // a0 in the rest body frame
};

// The limb table, in kTwistLimbNames order; -1 for unknown names.
const TwistLimb& twist_limb(int limb);
int find_twist_limb(const std::string& name);
// data/keypoint_set.h limb name (upperarm_l, ...) -> ours (l_upperarm, ...).
std::string twist_name_from_label(const std::string& label_limb);

// One link of the chain: the limb's rotation from the parent's rotation (since rest), the
// limb's current direction (any length, the parent's frame of reference) and its twist.
Eigen::Matrix3d limb_frame(const Eigen::Matrix3d& parent, const Eigen::Vector3d& rest_axis,
                           const Eigen::Vector3d& direction, double twist);

// Where the limb's reference perpendicular points (unit, perpendicular to `direction`).
inline Eigen::Vector3d limb_reference(const Eigen::Matrix3d& frame) { return frame.col(0); }

}  // namespace stickbot::infer

// infer/retarget/auto_map.h — a retargeting map for an unseen humanoid from its kinematic tree
// alone (`stickbot retarget --auto-map`, `stickbot robot info` "limbs").
//
// detect_limbs(model), on the neutral pose (joints at 0 clamped into limits, base at identity,
// URDF convention x forward, y left, z up):
//   * chains: the tree reduced to independent movable joints (mimics and wheels — unlimited
//     continuous leaf joints — dropped); every leaf ends a chain.
//   * a limb is the unshared tail of a chain (the joints no other chain uses). Legs: the two
//     limbs with at least 3 joints whose ends lie lowest and below the root. Arms: of the rest,
//     per side the limb with the longest path; side = sign of y of the limb's first joint.
//     Head: the remaining chain end highest and nearest the mid-plane, else the highest link
//     outside the limbs.
//   * elbow/knee: the limb joint nearest the middle of the limb's joint-to-joint path length.
//   * torso: the common ancestor of the arms; pelvis: the root link.
// auto_map(model, limbs): positions for pelvis (root), chest, head, shoulders, elbows, wrists,
// hips, knees, ankles, and toes (optional, on the sole's front: without them a foot turns freely
// about the ankle; over 110 HDM05 clips to the G1 they take the auto-map's error from 1.22x to
// 1.03x the hand-written map's); torso and forearm directions. The head (optional) rides on the detected
// head link when that lies above the shoulders, else on the torso link half an arm's length
// above the shoulders' midpoint, rigid on the chest (a robot without a head joint: the fallback
// head link can be a waist link below the chest, which cannot follow a human head); foot contacts (sole rectangle sized from
// the leg length at the lowest descendant frame of the foot) and balance when legs exist, with
// the G1 map's root weight (0.3) and contact speed (0.42 m/s): 1.28x -> 1.22x on those clips.
// Throws std::invalid_argument when no arm pair is found (nothing to retarget).
#pragma once

#include <string>
#include <vector>

#include "infer/retarget/retarget_map.h"
#include "infer/robot/robot_model.h"

namespace stickbot::infer {

struct Limb {
  bool found = false;
  std::vector<int> links;  // movable-joint links, first (shoulder/hip) to last (wrist/ankle)
  int start = -1, middle = -1, end = -1;
  double length = 0;       // joint-to-joint path length at the neutral pose (m)
};

struct LimbDetection {
  int pelvis = -1, torso = -1, head = -1;
  Limb left_arm, right_arm, left_leg, right_leg;
  bool has_legs() const { return left_leg.found && right_leg.found; }
  bool has_arms() const { return left_arm.found && right_arm.found; }
};

LimbDetection detect_limbs(const RobotModel& model);
RetargetMap auto_map(const RobotModel& model, const LimbDetection& limbs);

}  // namespace stickbot::infer

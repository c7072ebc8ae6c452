// data/discontinuity.h — label jumps no smooth motion can make, their repair and mask.
//
// Contract
//   A jump at frame t of series x: |wrap(x[t] - x[t-1])| > max_speed / fps (rad/s, default
//   1500 deg/s: faster than any human limb twists, far above 30-96 deg jumps at 120 fps).
//   Repair (choose the continuous branch): a jump within flip_tolerance of +-pi is a branch flip
//   (e.g. thigh twist + knee 360-theta): every later frame is shifted by pi until the flip back,
//   and those frames get kMaskRepaired. Jumps that are not flips stay and mark the frames within
//   mask_seconds around them (at least one frame each side) with kMaskJump.
//   Twist trades: when the upper arm and the forearm of one side both turn half a turn at the
//   same frame (+-1), the solver moved the twist from one to the other as the elbow passed
//   straight (the arm total and the joint positions stay continuous). That is not a flip: no
//   shift, the frames around get kMaskJump, and the report counts it in `trades`.
//   Straight elbows: arm limbs whose elbow flexion < straight_elbow get kMaskSingular, because the
//   solver's split of twist between upper arm and forearm is arbitrary there.
//   NaN labels are skipped (and marked kMaskMissing). Results per limb go to the report.
//
//   Arm branches (repair_arm_branches, after the jump repair; on by default): an arm's forearm
//   twist is only defined up to the mocap solver's choice of hand frame, and HDM05's solver puts
//   the whole hand half a turn round the forearm in some clips (e.g. every bd hopBothLegs clip,
//   left): the label is then ~180 deg off the same motion of other actors, out of the forearm's
//   anatomical pronation range. Per clip and side the pair (upper-arm shift, forearm shift) in
//   {(0,0), (0,pi), (pi,pi)} is chosen that brings the twists nearest the rest pose (least sum of
//   squared wrapped angles); a shift is taken only when it cuts that cost below
//   branch_gain x the unshifted cost. (0,pi) is a hand flip (arm total twist changes by pi);
//   (pi,pi) trades half a turn between upper arm and forearm (arm total unchanged) and is allowed
//   only when the elbow is nearly straight for the whole clip (no frame, or fewer than
//   branch_min_bent_s seconds, of flexion >= branch_bent), because a bent elbow fixes the upper arm's twist.
//   Shifted frames get kMaskRepaired. make_sequence applies hand flips to the motion as well
//   (the hand turned half a turn about the forearm), so keypoints, thumbs and labels agree.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "data/keypoint_set.h"
#include "data/labels.h"

namespace stickbot::data {

struct DiscontinuityOptions {
  double max_speed = 1500 * 3.14159265358979323846 / 180;  // rad/s
  double flip_tolerance = 25 * 3.14159265358979323846 / 180;
  double mask_seconds = 0.05;
  double straight_elbow = 20 * 3.14159265358979323846 / 180;  // rad; 0 disables
  bool repair = true;
  bool arm_branches = true;          // repair_arm_branches in make_sequence (when repair is on)
  double branch_gain = 0.5;          // a shift must cut the cost below this fraction
  // rad: elbow flexion that fixes the upper arm (= straight_elbow: every arm label the mask keeps
  // has its upper-arm twist set by the hinge plane, to 2-6 deg on HDM05 even at 20-45 deg)
  double branch_bent = 20 * 3.14159265358979323846 / 180;
  double branch_min_bent_s = 0;      // seconds of bent elbow that forbid the (pi, pi) trade (0: one frame)
};

struct LimbJumps {
  int jumps = 0;          // detected
  int flips_repaired = 0; // of those, branch flips repaired
  int trades = 0;         // of those, upper-arm / forearm twist trades (left, masked)
  int masked = 0;         // frames with kMaskJump
  double max_jump = 0;    // radians, largest |step|
  std::vector<int> frames;  // frame index of each detected jump
};

// The half-turn branch chosen per side (0 = left, 1 = right): shifts added to the upper-arm and
// forearm twists (0 or pi) and the costs that decided it (mean squared wrapped angle, rad^2).
struct ArmBranch {
  double upper = 0, fore = 0;
  double cost_before = 0, cost_after = 0;
  bool bent = false;  // the elbow was bent long enough to fix the upper arm
  bool hand_flip() const { return upper == 0 && fore != 0; }
};

struct JumpReport {
  std::array<LimbJumps, kLimbs> limbs;
  std::array<ArmBranch, 2> arms{};  // repair_arm_branches' choice (make_sequence fills it)
  int total_jumps() const;
};

// Detects (and optionally repairs) jumps in labels.twist in place; fills labels.mask; recomputes
// arm_total from the repaired twists.
JumpReport repair_discontinuities(Labels& labels, double fps, const DiscontinuityOptions& opt);

// Chooses and applies the arm branches (see above) to labels.twist, sets kMaskRepaired on the
// shifted limbs and recomputes arm_total. Needs labels.flexion.
std::array<ArmBranch, 2> repair_arm_branches(Labels& labels, double fps, const DiscontinuityOptions& opt);

}  // namespace stickbot::data

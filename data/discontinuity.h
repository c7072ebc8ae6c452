// data/discontinuity.h — label jumps no smooth motion can make, their repair and mask.
//
// Contract
//   A jump at frame t of series x: |wrap(x[t] - x[t-1])| > max_speed / fps (rad/s, default
//   1500 deg/s: faster than any human limb twists, far above 30-96 deg jumps at 120 fps).
//   Repair (choose the continuous branch): a jump within flip_tolerance of +-pi is a branch flip
//   (e.g. thigh twist + knee 360-theta): every later frame is shifted by pi until the flip back,
//   and those frames get kMaskRepaired. Jumps that are not flips stay and mark the frames within
//   mask_seconds around them (at least one frame each side) with kMaskJump.
//   Straight elbows: arm limbs whose elbow flexion < straight_elbow get kMaskSingular, because the
//   solver's split of twist between upper arm and forearm is arbitrary there.
//   NaN labels are skipped (and marked kMaskMissing). Results per limb go to the report.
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
};

struct LimbJumps {
  int jumps = 0;          // detected
  int flips_repaired = 0; // of those, branch flips repaired
  int masked = 0;         // frames with kMaskJump
  double max_jump = 0;    // radians, largest |step|
  std::vector<int> frames;  // frame index of each detected jump
};

struct JumpReport {
  std::array<LimbJumps, kLimbs> limbs;
  int total_jumps() const;
};

// Detects (and optionally repairs) jumps in labels.twist in place; fills labels.mask; recomputes
// arm_total from the repaired twists.
JumpReport repair_discontinuities(Labels& labels, double fps, const DiscontinuityOptions& opt);

}  // namespace stickbot::data

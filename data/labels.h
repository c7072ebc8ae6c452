// data/labels.h — what the models learn: limb twist, flexion, arm total twist, orientations.
//
// Contract (all radians; limb order = kLimbNames: upperarm_l, upperarm_r, forearm_l, forearm_r,
// thigh_l, thigh_r, shank_l, shank_r)
//   twist[t * 8 + l] in (-pi, pi]: the rotation of limb l about its own long axis relative to its
//     parent segment, measured from the skeleton's rest pose.
//     SwingTwist (default): D = R_rel(rest)^-1 * G_parent^T G_segment, decomposed D = swing * twist
//       about the segment's long axis (from -> to at rest, in the segment frame). Pure twist of theta
//       gives theta, a pure swing 0, and it is invariant to any rotation of the whole body.
//     StonesProjection (STONES Fig. 1b): the angle about the segment direction u from the parent's
//       medial-lateral axis projected onto the plane normal to u, to the segment's own lateral axis
//       projected the same way (both the body's right->left direction at rest, carried by the
//       frames). Singular where u is along the lateral axis (T-pose arms): NaN there (|projection|
//       < 1e-6) and flagged kMaskSingular within 10 degrees of it.
//   flexion[t * 4 + i], i = elbow_l, elbow_r, knee_l, knee_r: angle between the proximal and the
//     distal segment directions (0 = straight, pi = fully folded), from joint positions.
//   arm_total[t * 2 + s], s = left, right: wrap(twist upperarm + twist forearm), well defined where
//     the split between the two is not (straight elbow).
//   rotation[(t * 8 + l) * 9 ...]: the segment's rotation from its rest pose, world axes,
//     row-major 3x3; rot6d[(t * 8 + l) * 6 ...]: its first two columns (see data/rotation.h).
//   Requires a map with "limbs"; compute_labels does not allocate once `out` has the right size.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "data/fk.h"
#include "data/keypoint_set.h"

namespace stickbot::data {

enum class TwistMethod { SwingTwist, StonesProjection };

struct LimbJoints {
  int segment = -1, parent = -1, from = -1, to = -1;
};

struct LabelSetup {
  std::array<LimbJoints, kLimbs> limbs;
  std::array<Eigen::Vector3d, kLimbs> axis_local;    // long axis in the segment frame
  std::array<Eigen::Quaterniond, kLimbs> rest_rel;   // parent -> segment at rest
  std::array<Eigen::Matrix3d, kLimbs> seg_rest, par_rest;
  Eigen::Vector3d lateral_rest = Eigen::Vector3d::UnitX();  // body right -> left at rest, world
};

LabelSetup setup_labels(const Skeleton& skel, const SkeletonMap& map);

struct Labels {
  int frames = 0;
  std::vector<double> twist, flexion, arm_total, rotation, rot6d;
  std::vector<uint8_t> mask;  // frames * 8, kMask* bits (filled by the discontinuity pass)
};

// mask bits per frame and limb
constexpr uint8_t kMaskJump = 1;      // near a discontinuity no smooth motion makes (unrepaired)
constexpr uint8_t kMaskRepaired = 2;  // value moved to the continuous branch by repair
constexpr uint8_t kMaskMissing = 4;   // a keypoint of the limb was missing (gap-filled or NaN)
constexpr uint8_t kMaskSingular = 8;  // the twist is ill-defined here (straight elbow; STONES singularity)

void compute_labels(const LabelSetup& setup, const Poses& poses, TwistMethod method, Labels& out);

}  // namespace stickbot::data

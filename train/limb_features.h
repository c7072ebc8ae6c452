// train/limb_features.h — limb-frame features of a 3D stick figure for the rotation models.
//
// Why: a limb's twist is a smooth function of where the joints are, but a very nonlinear one
// of raw coordinates (angles between cross products in frames built from other joints). On
// HDM05 (issue 5) the twists are fixed to a few degrees by the joint positions wherever the
// elbow or knee is bent: the upper arm by the elbow's hinge plane in the thorax frame, the
// forearm by the hand plane (hand tip + thumb) in the forearm frame. A small recurrent net did
// not find those functions from 72 coordinates; given the angles' sines and cosines it only
// has to map them, nearly linearly.
//
// Contract
//   LimbFeatureIndex::from(set) finds the keypoints by name (stick24 / Kinect v2 names:
//     SpineBase, SpineMid, SpineShoulder, Shoulder/Elbow/Wrist/HandTip/Thumb, Hip/Knee/Ankle/
//     Foot + Left/Right). Throws std::invalid_argument naming the set and the missing keypoint.
//   limb_features(ix, pos, out): pos = one frame, K x 3 floats (any rigid frame and scale: every
//     feature is a direction or an angle, so rotation, translation and size drop out);
//     writes kLimbFeatures floats to out. Per arm (left, right; 16 each), in the thorax frame
//     (x = right -> left shoulder, y = spine up, z = forward):
//       upper-arm direction (3), elbow hinge normal (3), upper-arm twist from the hinge plane
//       as (cos, sin) (2), forearm twist from the hand plane as (cos, sin) (2), hand direction
//       in the forearm frame (3), cos of the elbow angle (1), arm total twist from the hand
//       plane about the upper arm (cos, sin) (2);
//     per leg (left, right; 10 each), in the pelvis frame (x = right -> left hip, y = from the
//     hips' midpoint up to SpineBase):
//       thigh direction (3), knee hinge normal (3), thigh twist from the knee plane (cos, sin)
//       (2), from the foot direction (cos, sin) (2).
//   A feature that is undefined in the frame (straight elbow or knee: no hinge plane; a missing
//   keypoint: NaN input) is 0, fading in linearly below 20 deg; twist labels are masked there anyway (data/labels.h). No
//   allocation; the angles' zero points are arbitrary but fixed, so the map to a label is a
//   constant offset the network learns.
#pragma once

#include <vector>

#include "data/keypoint_set.h"

namespace stickbot::train {

constexpr int kLimbFeatures = 52;

struct LimbFeatureIndex {
  int spine_base = -1, spine_mid = -1, spine_shoulder = -1;
  int shoulder[2]{}, elbow[2]{}, wrist[2]{}, hand_tip[2]{}, thumb[2]{};
  int hip[2]{}, knee[2]{}, ankle[2]{}, foot[2]{};
  static LimbFeatureIndex from(const data::KeypointSet& set);
};

void limb_features(const LimbFeatureIndex& ix, const float* pos, float* out);

// Turning a limb about its own long axis (the twist augmentation): the keypoints below `to` in
// the set's edge tree turn about the line from -> to. Turning upper arm l by a adds a to its
// twist label and leaves the forearm's (relative to the upper arm) alone; likewise forearm
// (hand points about elbow -> wrist) and thigh (ankle, foot about hip -> knee). Right-handed
// about from -> to, which is the labels' sign (data/labels.h swing-twist) in any proper frame.
struct TwistChain {
  int limb = -1;  // data/labels.h limb index: upperarm_l/r 0/1, forearm_l/r 2/3, thigh_l/r 4/5
  int from = -1, to = -1;
  std::vector<int> distal;
};
std::vector<TwistChain> twist_chains(const data::KeypointSet& set, const LimbFeatureIndex& ix);
void apply_twist(const TwistChain& c, double angle, float* pos);  // pos: K x 3, in place

}  // namespace stickbot::train

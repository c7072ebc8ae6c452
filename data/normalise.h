// data/normalise.h — STONES normalisation of 3D keypoints (paper section 3.4).
//
// Contract
//   For every frame: translate so the pelvis centre (the set's frame.origin, or the mid-point of
//   its left and right hips) is the origin, and rotate about the vertical axis so the coronal
//   plane is parallel to the image plane of a camera looking along -Z: afterwards +X points from
//   the right hip to the left hip (projected on the horizontal plane), +Y is up, +Z = X x Y is the
//   subject's forward direction. `up` is the world's vertical axis (0 = x, 1 = y, 2 = z).
//   Optional scale normalisation divides by the sequence's median RMS distance of the keypoints
//   from the origin (returned), so subjects of different size overlap.
//   Frames with a missing origin or hip give NaN. Output may alias nothing; sizes T * K.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "data/keypoint_set.h"

namespace stickbot::data {

struct NormaliseResult {
  double scale = 1;  // divided by (1 when not scaling)
};

NormaliseResult normalise_stones(const std::vector<Eigen::Vector3d>& in, int frames, const KeypointSet& set, int up,
                                 bool scale, std::vector<Eigen::Vector3d>& out);
// Pelvis centre per frame (origin keypoint or mid-hips).
Eigen::Vector3d pelvis_centre(const Eigen::Vector3d* frame, const KeypointSet& set);
int axis_index(const std::string& axis);  // "x"|"y"|"z" -> 0|1|2, else DataError

}  // namespace stickbot::data

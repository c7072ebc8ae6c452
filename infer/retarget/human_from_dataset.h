// infer/retarget/human_from_dataset.h — canonical human keypoints from one sequence of a
// stickbot HDF5 dataset (data/dataset.h; `stickbot retarget --input ds.h5 --sequence NAME`).
//
// keypoints3d (T x K x 3, metres, the source's axes) are turned to z up like
// infer/retarget/human_from_clip.h (y-up (x, y, z) -> (z, x, y)). Keypoint names come from the
// dataset's keypoint set landmarks (models/keypoints/*.json: pelvis, neck, shoulder_l, hand_l,
// thumb_l, foot_tip_l, ...) mapped to the canonical names of infer/retarget/human_motion.h
// (l_shoulder, l_hand, l_thumb, l_toe, ...); the set's "neck" (the point between the shoulders)
// also serves as "chest" when the set has none. Twist labels are not imported (see the .cpp).
// Errors: data::DataError / std::invalid_argument naming the file and sequence.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "data/keypoint_set.h"
#include "infer/retarget/human_motion.h"

namespace stickbot::infer {

HumanMotion human_motion_from_dataset(const std::string& path, const std::string& sequence);
// landmark (data/ keypoint sets) -> canonical keypoint name ("" when there is none)
std::string canonical_from_landmark(const std::string& landmark);

// Which canonical keypoints a keypoint set's columns give: names[i] is the midpoint of columns
// column[i] and column2[i] of `keypoint_names` (the set's names in the data's order; the same
// column twice for a keypoint of its own). Landmarks without a canonical name are left out, the
// first of duplicates wins, the set's "neck" also serves as "chest" when there is none, and a
// set without them (COCO) gets "pelvis" between the hips and "neck"/"chest" between the
// shoulders. The one mapping both the dataset reader and the real-time runtime (infer/runtime)
// use, so a streamed clip gives the retargeter exactly the same input.
struct CanonicalLayout {
  std::vector<std::string> names;
  std::vector<int> column, column2;
  Eigen::Vector3d point(const Eigen::Vector3d* p, size_t i) const { return 0.5 * (p[column[i]] + p[column2[i]]); }
};
CanonicalLayout canonical_layout(const data::KeypointSet& set, const std::vector<std::string>& keypoint_names);

// A point of a source whose vertical axis is `up` ("x", "y" or "z") in the z-up world of
// human_motion.h, by the cyclic permutation of infer/retarget/human_from_clip.h.
inline Eigen::Vector3d to_z_up(double x, double y, double z, const std::string& up) {
  if (up == "y") return {z, x, y};
  if (up == "x") return {y, z, x};
  return {x, y, z};
}

}  // namespace stickbot::infer

// infer/retarget/human_from_dataset.h — canonical human keypoints from one sequence of a
// stickbot HDF5 dataset (data/dataset.h; `stickbot retarget --input ds.h5 --sequence NAME`).
//
// keypoints3d (T x K x 3, metres, the source's axes) are turned to z up like
// infer/retarget/human_from_clip.h (y-up (x, y, z) -> (z, x, y)). Keypoint names come from the
// dataset's keypoint set landmarks (models/keypoints/*.json: pelvis, neck, shoulder_l, hand_l,
// thumb_l, foot_tip_l, ...) mapped to the canonical names of infer/retarget/human_motion.h
// (l_shoulder, l_hand, l_thumb, l_toe, ...); the set's "neck" (the point between the shoulders)
// also serves as "chest" when the set has none. Twist labels are not imported (their
// convention differs from the maps' "twist"; see the .cpp).
// Errors: data::DataError / std::invalid_argument naming the file and sequence.
#pragma once

#include <string>

#include "infer/retarget/human_motion.h"

namespace stickbot::infer {

HumanMotion human_motion_from_dataset(const std::string& path, const std::string& sequence);
// landmark (data/ keypoint sets) -> canonical keypoint name ("" when there is none)
std::string canonical_from_landmark(const std::string& landmark);

}  // namespace stickbot::infer

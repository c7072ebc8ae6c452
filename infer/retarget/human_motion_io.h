// infer/retarget/human_motion_io.h — the keypoint JSON format (`stickbot retarget --input
// x.keypoints.json`): the format-free retargeting input, e.g. from a pose estimator.
//
//   {"fps": 30, "names": ["pelvis", "l_hip", ...],
//    "positions": [ [[x, y, z], ...one per name], ...one per frame ],      metres, z up
//    "twist_names": ["l_forearm", ...], "twists": [[radians, ...], ...]}  (optional)
// null coordinates read as NaN, which HumanMotion::validate() rejects with the frame and name.
// Errors: std::invalid_argument "FILE: positions[12][3]: expected [x, y, z]".
#pragma once

#include <string>

#include "infer/retarget/human_motion.h"

namespace stickbot::infer {

HumanMotion read_human_motion_json(const std::string& path);
std::string human_motion_json(const HumanMotion& motion);

}  // namespace stickbot::infer

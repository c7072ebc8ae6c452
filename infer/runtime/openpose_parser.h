// infer/runtime/openpose_parser.h — OpenPose BODY_25 JSON (one document per frame: a file of a
// --write_json folder, or one compact document per line): people[0].pose_keypoints_2d, 25 x
// (x, y, confidence) in pixels, mapped onto a declared keypoint set by landmark.
//
// BODY_25 order: nose, neck, r/l shoulder, elbow, wrist (2-7), mid-hip (8), r hip, knee,
// ankle (9-11), l hip, knee, ankle (12-14), r/l eye, r/l ear (15-18), l big toe, small toe,
// heel (19-21), r big toe, small toe, heel (22-24). OpenPose writes (0, 0, 0) for keypoints it
// did not find: confidence 0 = missing. No people = an empty frame. The set must not need a
// landmark BODY_25 lacks (the constructor throws std::invalid_argument naming it: h36m17 needs
// spine_mid; use coco17). The lexer allocates a few small buffers per document (see
// json_frame_parser.h); nothing else here does.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "data/keypoint_set.h"
#include "infer/runtime/input_frame.h"

namespace stickbot::infer {

// BODY_25 index of a landmark name of models/keypoints (foot_tip = big toe), -1 if none.
int body25_index(const std::string& landmark);

class OpenPoseParser {
 public:
  explicit OpenPoseParser(const data::KeypointSet& set);
  ParseResult parse(const char* begin, const char* end, InputFrame& out);

 private:
  std::vector<int> from_body25_;  // per set keypoint
  std::array<double, 75> staging_{};
};

}  // namespace stickbot::infer

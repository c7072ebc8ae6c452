// infer/runtime/json_frame_parser.h — one JSON Lines frame of the keypoint stream
// (docs/formats-stream.md), parsed with nlohmann-json's SAX interface straight into an
// InputFrame: no document tree is built.
//
//   {"t": 0.033, "keypoints3d": [[x, y, z], ...]}        3D, [x, y, z, conf] also accepted
//   {"t": 0.033, "keypoints2d": [[u, v, conf], ...]}     2D, [u, v] also accepted
//   null for a keypoint or a coordinate = missing; other keys are ignored; a line without
//   keypoints (or "keypoints3d": []) is an empty frame.
// Malformed lines (not JSON, not an object, wrong shapes, both arrays) come back as
// ParseStatus::Malformed with a static reason. nlohmann's lexer itself allocates a few small
// buffers per line (its token buffer); nothing else here does.
#pragma once

#include "infer/runtime/input_frame.h"

namespace stickbot::infer {

ParseResult parse_json_frame(const char* begin, const char* end, InputFrame& out);

}  // namespace stickbot::infer

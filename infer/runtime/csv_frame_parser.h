// infer/runtime/csv_frame_parser.h — one CSV row of the keypoint stream (docs/formats-stream.md):
//
//   t, then per keypoint x,y,z (3D, --dims 3; or x,y,z,conf) or u,v (2D; or u,v,conf)
//
// in the declared keypoint set's order. An empty field, "nan" or "null" is missing. A first
// line whose first field is not a number is a header (CsvFrameParser skips it once). No
// allocation.
#pragma once

#include "infer/runtime/input_frame.h"

namespace stickbot::infer {

class CsvFrameParser {
 public:
  CsvFrameParser(int keypoints, int dims) : keypoints_(keypoints), dims_(dims) {}
  ParseResult parse(const char* begin, const char* end, InputFrame& out);

 private:
  int keypoints_, dims_;
  bool first_line_ = true;
};

}  // namespace stickbot::infer

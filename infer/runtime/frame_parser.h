// infer/runtime/frame_parser.h — one front for the stream formats (docs/formats-stream.md):
// JSON Lines (infer/runtime/json_frame_parser.h), CSV rows (csv_frame_parser.h) and OpenPose
// BODY_25 documents (openpose_parser.h), each filling an InputFrame of the declared set.
#pragma once

#include <memory>
#include <string>

#include "data/keypoint_set.h"
#include "infer/runtime/csv_frame_parser.h"
#include "infer/runtime/input_frame.h"
#include "infer/runtime/openpose_parser.h"

namespace stickbot::infer {

enum class InputFormat { JsonLines, Csv, OpenPose };
InputFormat parse_input_format(const std::string& s);  // jsonl | csv | openpose

class FrameParser {
 public:
  FrameParser(InputFormat format, const data::KeypointSet& set, int dims);
  ParseResult parse(const char* begin, const char* end, InputFrame& out);
  InputFormat format() const { return format_; }

 private:
  InputFormat format_;
  CsvFrameParser csv_;
  std::unique_ptr<OpenPoseParser> openpose_;
};

}  // namespace stickbot::infer

#include "infer/runtime/frame_parser.h"

#include <stdexcept>

#include "infer/runtime/json_frame_parser.h"

namespace stickbot::infer {

InputFormat parse_input_format(const std::string& s) {
  if (s == "jsonl" || s == "json") return InputFormat::JsonLines;
  if (s == "csv") return InputFormat::Csv;
  if (s == "openpose") return InputFormat::OpenPose;
  throw std::invalid_argument("--input-format '" + s + "': expected jsonl, csv or openpose");
}

FrameParser::FrameParser(InputFormat format, const data::KeypointSet& set, int dims)
    : format_(format), csv_(set.size(), dims) {
  if (format == InputFormat::OpenPose) openpose_ = std::make_unique<OpenPoseParser>(set);
}

ParseResult FrameParser::parse(const char* begin, const char* end, InputFrame& out) {
  switch (format_) {
    case InputFormat::JsonLines: return parse_json_frame(begin, end, out);
    case InputFormat::Csv: return csv_.parse(begin, end, out);
    case InputFormat::OpenPose: return openpose_->parse(begin, end, out);
  }
  return {ParseStatus::Malformed, "unknown format"};
}

}  // namespace stickbot::infer

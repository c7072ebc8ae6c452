#include "infer/runtime/json_frame_parser.h"

#include <cstring>
#include <nlohmann/json.hpp>

namespace stickbot::infer {

namespace {

using json = nlohmann::json;

// Depth 1 is the top object; keypoint entries are arrays at depth 3.
class FrameSax {
 public:
  explicit FrameSax(InputFrame& out) : out_(out) {}
  const char* error = nullptr;

  bool null() { return value(NAN, true); }
  bool boolean(bool) { return other("expected numbers"); }
  bool number_integer(json::number_integer_t v) { return value(double(v), false); }
  bool number_unsigned(json::number_unsigned_t v) { return value(double(v), false); }
  bool number_float(json::number_float_t v, const json::string_t&) { return value(v, false); }
  bool string(json::string_t&) { return other("expected a number, got a string"); }
  bool binary(json::binary_t&) { return other("unexpected binary value"); }
  bool start_object(std::size_t) {
    if (depth_ == 0) {
      depth_ = 1;
      return true;
    }
    if (field_ == Field::Keypoints) return fail("keypoints: expected [x, y, ...] per keypoint, got an object");
    if (field_ == Field::Time && depth_ == 1) return fail("t: expected a number");
    ++depth_;
    return true;
  }
  bool end_object() {
    --depth_;
    if (depth_ == 1) field_ = Field::None;
    return true;
  }
  bool key(json::string_t& k) {
    if (depth_ != 1) return true;
    if (k == "t") field_ = Field::Time;
    else if (k == "keypoints2d" || k == "keypoints3d") {
      const int dims = k[9] == '2' ? 2 : 3;
      if (out_.dims != 0 && out_.dims != dims) return fail("both keypoints2d and keypoints3d given");
      out_.dims = dims;
      field_ = Field::Keypoints;
    } else {
      field_ = Field::Other;
    }
    return true;
  }
  bool start_array(std::size_t) {
    if (depth_ == 0) return fail("expected a JSON object per line");
    ++depth_;
    if (field_ != Field::Keypoints) {
      if (field_ == Field::Time && depth_ == 2) return fail("t: expected a number");
      return true;
    }
    if (depth_ == 3) {
      coord_ = 0;
      return true;
    }
    if (depth_ > 3) return fail("keypoints: nested too deep (expected [[x, y, ...], ...])");
    return true;
  }
  bool end_array() {
    if (field_ == Field::Keypoints && depth_ == 3) {
      const int lo = out_.dims, hi = out_.dims + 1;
      if (coord_ < lo || coord_ > hi)
        return fail(out_.dims == 2 ? "keypoints2d: expected [u, v] or [u, v, conf] per keypoint"
                                   : "keypoints3d: expected [x, y, z] or [x, y, z, conf] per keypoint");
      ++out_.count;
    }
    --depth_;
    if (depth_ == 1) field_ = Field::None;
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) {
    if (!error) error = "not valid JSON";
    return false;
  }

 private:
  enum class Field { None, Time, Keypoints, Other };
  InputFrame& out_;
  Field field_ = Field::None;
  int depth_ = 0, coord_ = 0;

  bool fail(const char* why) {
    if (!error) error = why;
    return false;
  }
  bool other(const char* why) {
    if (depth_ == 0) return fail("expected a JSON object per line");
    if (field_ == Field::Time && depth_ == 1) return fail("t: expected a number");
    if (field_ == Field::Keypoints) return fail(why);
    return true;
  }
  bool value(double v, bool is_null) {
    if (depth_ == 0) return fail("expected a JSON object per line");
    if (field_ == Field::Time && depth_ == 1) {
      if (is_null) return true;
      out_.t = v;
      return true;
    }
    if (field_ != Field::Keypoints) return true;
    if (depth_ == 1) return is_null ? true : fail("keypoints: expected an array of keypoints");
    if (depth_ == 2) {  // a null keypoint: missing
      if (!is_null) return fail("keypoints: expected [x, y, ...] per keypoint, got a bare number");
      if (out_.count < out_.capacity()) out_.confidence[size_t(out_.count)] = 0;
      ++out_.count;
      return true;
    }
    const int k = out_.count;
    if (k < out_.capacity() && coord_ <= out_.dims) {
      if (coord_ < out_.dims) out_.values[size_t(k) * 3 + coord_] = v;
      else out_.confidence[size_t(k)] = is_null ? 0.0 : v;
    }
    ++coord_;
    return true;
  }
};

}  // namespace

ParseResult parse_json_frame(const char* begin, const char* end, InputFrame& out) {
  out.clear();
  const char* p = begin;
  while (p < end && (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')) ++p;
  if (p == end) return {ParseStatus::Blank, "blank line"};
  FrameSax sax(out);
  const bool ok = json::sax_parse(p, end, &sax);
  if (!ok || sax.error) {
    out.clear();
    return {ParseStatus::Malformed, sax.error ? sax.error : "not valid JSON"};
  }
  return {};
}

}  // namespace stickbot::infer

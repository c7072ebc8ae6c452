#include "infer/runtime/openpose_parser.h"

#include <nlohmann/json.hpp>
#include <stdexcept>

namespace stickbot::infer {

namespace {

using json = nlohmann::json;

const char* const kBody25[25] = {"nose",       "neck",        "shoulder_r", "elbow_r",   "wrist_r",   "shoulder_l",
                                 "elbow_l",    "wrist_l",     "pelvis",     "hip_r",     "knee_r",    "ankle_r",
                                 "hip_l",      "knee_l",      "ankle_l",    "eye_r",     "eye_l",     "ear_r",
                                 "ear_l",      "big_toe_l",   "small_toe_l", "heel_l",   "big_toe_r", "small_toe_r",
                                 "heel_r"};

// Reads people[0].pose_keypoints_2d; everything else is skipped.
class OpenPoseSax {
 public:
  explicit OpenPoseSax(std::array<double, 75>& out) : out_(out) {}
  const char* error = nullptr;
  int values = 0;
  bool found = false;

  bool null() { return number(0); }
  bool boolean(bool) { return in_pose() ? fail("pose_keypoints_2d: expected numbers") : true; }
  bool number_integer(json::number_integer_t v) { return number(double(v)); }
  bool number_unsigned(json::number_unsigned_t v) { return number(double(v)); }
  bool number_float(json::number_float_t v, const json::string_t&) { return number(v); }
  bool string(json::string_t&) { return in_pose() ? fail("pose_keypoints_2d: expected numbers") : true; }
  bool binary(json::binary_t&) { return true; }
  bool start_object(std::size_t) {
    ++depth_;
    if (depth_ == 1) return true;
    if (depth_ == 3 && people_) ++person_;  // person_ 1 = people[0]
    return !in_pose() || fail("pose_keypoints_2d: expected numbers");
  }
  bool end_object() {
    --depth_;
    if (depth_ == 2) key_pose_ = false;
    return true;
  }
  bool key(json::string_t& k) {
    if (depth_ == 1) people_ = k == "people";
    if (depth_ == 3 && people_ && person_ == 1) key_pose_ = k == "pose_keypoints_2d";
    else if (depth_ == 3) key_pose_ = false;
    return true;
  }
  bool start_array(std::size_t) {
    if (depth_ == 0) return fail("expected an OpenPose JSON object");
    ++depth_;
    if (in_pose()) {
      if (depth_ != 4) return fail("pose_keypoints_2d: expected a flat array of numbers");
      found = true;
    }
    return true;
  }
  bool end_array() {
    --depth_;
    if (depth_ == 1) people_ = false;
    if (depth_ == 3) key_pose_ = false;
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) {
    if (!error) error = "not valid JSON";
    return false;
  }

 private:
  std::array<double, 75>& out_;
  int depth_ = 0, person_ = 0;
  bool people_ = false, key_pose_ = false;

  bool in_pose() const { return people_ && person_ == 1 && key_pose_ && depth_ >= 4; }
  bool fail(const char* why) {
    if (!error) error = why;
    return false;
  }
  bool number(double v) {
    if (depth_ == 0) return fail("expected an OpenPose JSON object");
    if (!in_pose()) return true;
    if (values < 75) out_[size_t(values)] = v;
    ++values;
    return true;
  }
};

}  // namespace

int body25_index(const std::string& landmark) {
  const std::string lm = landmark == "foot_tip_l" ? "big_toe_l" : landmark == "foot_tip_r" ? "big_toe_r" : landmark;
  for (int i = 0; i < 25; ++i)
    if (lm == kBody25[i]) return i;
  return -1;
}

OpenPoseParser::OpenPoseParser(const data::KeypointSet& set) {
  for (const data::Keypoint& k : set.keypoints) {
    const int i = body25_index(k.landmark);
    if (i < 0)
      throw std::invalid_argument("OpenPose BODY_25 has no '" + k.landmark + "' (keypoint '" + k.name + "' of set '" + set.name +
                                  "'): declare a set BODY_25 covers, e.g. --keypoints coco17");
    from_body25_.push_back(i);
  }
}

ParseResult OpenPoseParser::parse(const char* begin, const char* end, InputFrame& out) {
  out.clear();
  const char* p = begin;
  while (p < end && (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')) ++p;
  if (p == end) return {ParseStatus::Blank, "blank line"};
  OpenPoseSax sax(staging_);
  if (!json::sax_parse(p, end, &sax) || sax.error) return {ParseStatus::Malformed, sax.error ? sax.error : "not valid JSON"};
  if (!sax.found || sax.values == 0) return {};  // nobody in view: an empty frame
  if (sax.values != 75) return {ParseStatus::Malformed, "pose_keypoints_2d: expected 25 x (x, y, confidence) = 75 numbers (BODY_25)"};
  out.dims = 2;
  out.count = int(from_body25_.size());
  for (size_t k = 0; k < from_body25_.size(); ++k) {
    const double* v = &staging_[size_t(from_body25_[k]) * 3];
    out.values[k * 3] = v[0];
    out.values[k * 3 + 1] = v[1];
    out.confidence[k] = v[2];
  }
  return {};
}

}  // namespace stickbot::infer

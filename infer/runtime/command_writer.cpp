#include "infer/runtime/command_writer.h"

#include <Eigen/Geometry>
#include <charconv>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace stickbot::infer {

namespace {

struct Out {
  char* p;
  char* end;
  void text(const char* s) {
    const size_t n = std::strlen(s);
    if (p + n <= end) {
      std::memcpy(p, s, n);
      p += n;
    }
  }
  void ch(char c) {
    if (p < end) *p++ = c;
  }
  void number(double v) {
    if (!std::isfinite(v)) {  // cannot happen after the safety layer; keep the line valid anyway
      text("null");
      return;
    }
    const auto r = std::to_chars(p, end, v);
    if (r.ec == std::errc()) p = r.ptr;
  }
  void integer(long v) {
    const auto r = std::to_chars(p, end, v);
    if (r.ec == std::errc()) p = r.ptr;
  }
};

void base_values(const Pose& b, double out[7]) {
  Eigen::Quaterniond q(b.R);
  if (q.w() < 0) q.coeffs() *= -1;
  out[0] = b.p.x(), out[1] = b.p.y(), out[2] = b.p.z();
  out[3] = q.x(), out[4] = q.y(), out[5] = q.z(), out[6] = q.w();
}

}  // namespace

CommandFormat parse_command_format(const std::string& s) {
  if (s == "json" || s == "jsonl") return CommandFormat::Json;
  if (s == "csv") return CommandFormat::Csv;
  if (s == "unitree-csv") return CommandFormat::UnitreeCsv;
  throw std::invalid_argument("--format '" + s + "': expected json, csv or unitree-csv");
}

CommandWriter::CommandWriter(CommandFormat format, const std::string& robot, double fps, const std::vector<std::string>& names)
    : format_(format), robot_(robot), fps_(fps), names_(names), buf_(512 + 32 * (names.size() + 8)) {}

std::string CommandWriter::header() const {
  if (format_ == CommandFormat::UnitreeCsv) return "";
  if (format_ == CommandFormat::Csv) {
    std::string h = "time,x,y,z,qx,qy,qz,qw";
    for (const auto& n : names_) h += "," + n;
    return h + "\n";
  }
  const nlohmann::json j = {{"stickbot", "infer"},
                            {"robot", robot_},
                            {"fps", fps_},
                            {"joint_names", names_},
                            {"base_fields", {"x", "y", "z", "qx", "qy", "qz", "qw"}}};
  return j.dump() + "\n";
}

const char* CommandWriter::format(const Command& c, size_t& length) {
  Out o{buf_.data(), buf_.data() + buf_.size()};
  double b[7];
  base_values(c.state.base, b);
  if (format_ == CommandFormat::Json) {
    o.text("{\"t\":");
    o.number(c.t);
    o.text(",\"i\":");
    o.integer(c.index);
    o.text(",\"status\":\"");
    o.text(command_status_name(c.status));
    o.text("\",\"held\":");
    o.integer(c.keypoints_held);
    o.text(",\"frozen\":");
    o.integer(c.joints_frozen);
    o.text(",\"base\":[");
    for (int i = 0; i < 7; ++i) {
      if (i) o.ch(',');
      o.number(b[i]);
    }
    o.text("],\"q\":[");
    for (Eigen::Index i = 0; i < c.state.q.size(); ++i) {
      if (i) o.ch(',');
      o.number(c.state.q[i]);
    }
    o.text("]}\n");
  } else {
    if (format_ == CommandFormat::Csv) {
      o.number(c.t);
      o.ch(',');
    }
    for (int i = 0; i < 7; ++i) {
      if (i) o.ch(',');
      o.number(b[i]);
    }
    for (Eigen::Index i = 0; i < c.state.q.size(); ++i) {
      o.ch(',');
      o.number(c.state.q[i]);
    }
    o.ch('\n');
  }
  length = size_t(o.p - buf_.data());
  return buf_.data();
}

}  // namespace stickbot::infer

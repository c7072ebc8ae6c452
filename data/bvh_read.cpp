#include <charconv>
#include <cmath>

#include "data/bvh.h"
#include "data/error.h"
#include "data/rotation.h"
#include "data/text_cursor.h"

namespace stickbot::data {

namespace {

bool channel_kind(std::string_view t, int& k) {
  const std::string l = lower(t);
  static const char* names[6] = {"xposition", "yposition", "zposition", "xrotation", "yrotation", "zrotation"};
  for (int i = 0; i < 6; ++i)
    if (l == names[i]) {
      k = i;
      return true;
    }
  return false;
}

// Longest path between two joints along offsets; where position channels replace an offset, the
// first frame's values count instead (except below the root, where they carry the root motion).
double skeleton_size(const BvhClip& b) {
  const int J = b.skeleton.size();
  std::vector<double> down(J, 0.0);  // longest path from joint j down to a leaf
  double best = 0;
  for (int j = J - 1; j >= 1; --j) {
    const int p = b.skeleton.joints[j].parent;
    Eigen::Vector3d v = b.skeleton.joints[j].offset;
    bool has_pos = false;
    for (size_t i = 0; i < b.channels[j].size(); ++i) {
      const int k = b.channels[j][i];
      if (k >= 3) continue;
      has_pos = true;
      if (b.frames > 0) v[k] = b.values[b.first_channel[j] + i];
    }
    const double len = (has_pos && p == 0) ? 0.0 : v.norm();
    const double through = down[j] + len;
    best = std::max(best, down[p] + through);
    down[p] = std::max(down[p], through);
  }
  return best;
}

}  // namespace

double parse_length_unit(const std::string& unit) {
  const std::string u = lower(unit);
  if (u == "m" || u == "meter" || u == "meters" || u == "metre" || u == "metres") return 1.0;
  if (u == "cm" || u == "centimeters" || u == "centimetres") return 0.01;
  if (u == "mm" || u == "millimeters" || u == "millimetres") return 0.001;
  if (u == "in" || u == "inch" || u == "inches") return 0.0254;
  if (u == "ft" || u == "feet" || u == "foot") return 0.3048;
  double v;
  if (parse_double(unit, v) && v > 0) return v;
  fail("unknown length unit '" + unit + "': expected m, cm, mm, in, ft or metres per unit as a number");
}

BvhClip read_bvh(const std::string& path, double metres_per_unit) {
  return parse_bvh(path, read_file(path), metres_per_unit);
}

BvhClip parse_bvh(const std::string& source, const std::string& text, double metres_per_unit) {
  BvhClip b;
  b.source = source;
  TextCursor c(source, text);
  if (!c.next_nonempty_line() || lower(c.next_token()) != "hierarchy")
    c.fail("expected 'HIERARCHY' (is this a BVH file?), got " + quote_token(std::string(c.line())));
  std::vector<int> stack;  // open joints
  int pending = -2;        // joint declared, waiting for '{'
  bool done = false;
  auto add_joint = [&](std::string name, int parent, bool end) {
    if (name.empty()) c.fail("expected a joint name");
    if (b.skeleton.find(name) >= 0) {
      if (!end) c.fail("joint name '" + name + "' repeats");
      for (int k = 2;; ++k)
        if (b.skeleton.find(name + std::to_string(k)) < 0) {
          name += std::to_string(k);
          break;
        }
    }
    b.skeleton.joints.push_back({name, parent, Eigen::Vector3d::Zero()});
    b.channels.emplace_back();
    b.end_site.push_back(end);
    return b.skeleton.size() - 1;
  };
  std::vector<bool> have_offset;
  while (!done) {
    if (!c.next_line()) c.fail("expected 'MOTION' after the hierarchy, got <end of file>");
    for (std::string_view t = c.next_token(); !t.empty(); t = c.next_token()) {
      const std::string k = lower(t);
      if (k == "root" || k == "joint") {
        if (pending != -2) c.fail("expected '{' after a joint name");
        if (k == "root" && !b.skeleton.joints.empty()) c.fail("expected one ROOT (multiple skeletons are not supported)");
        if (k == "joint" && stack.empty()) c.fail("expected 'ROOT' before 'JOINT'");
        std::string name(trim(c.rest()));
        if (!name.empty() && name.back() == '{') {
          name = std::string(trim(std::string_view(name).substr(0, name.size() - 1)));
          pending = add_joint(name, stack.empty() ? -1 : stack.back(), false);
          stack.push_back(pending);
          pending = -2;
        } else {
          pending = add_joint(name, stack.empty() ? -1 : stack.back(), false);
        }
        while (!c.next_token().empty()) {}
        break;
      } else if (k == "end") {
        if (stack.empty()) c.fail("expected 'End Site' inside a joint");
        std::string_view s = c.next_token();
        if (lower(s) != "site" && lower(s) != "site{") c.fail("expected 'End Site', got " + quote_token(std::string(c.line())));
        const int parent = stack.back();
        pending = add_joint(b.skeleton.joints[parent].name + "_end", parent, true);
        if (lower(s) == "site{") {
          stack.push_back(pending);
          pending = -2;
        }
      } else if (k == "{") {
        if (pending == -2) c.fail("expected ROOT, JOINT or End Site before '{'");
        stack.push_back(pending);
        pending = -2;
      } else if (k == "}") {
        if (stack.empty()) c.fail("unbalanced '}'");
        stack.pop_back();
      } else if (k == "offset") {
        if (stack.empty() || pending != -2) c.fail("expected OFFSET inside a joint's braces");
        Eigen::Vector3d o;
        for (int i = 0; i < 3; ++i) o[i] = c.number("3 OFFSET values");
        b.skeleton.joints[stack.back()].offset = o;
      } else if (k == "channels") {
        if (stack.empty() || pending != -2) c.fail("expected CHANNELS inside a joint's braces");
        const long n = c.integer("channel count");
        if (n < 0 || n > 6) c.fail("expected a channel count of 0 to 6, got " + std::to_string(n));
        if (b.end_site[stack.back()]) c.fail("End Site cannot have CHANNELS");
        auto& ch = b.channels[stack.back()];
        if (!ch.empty()) c.fail("CHANNELS given twice for joint '" + b.skeleton.joints[stack.back()].name + "'");
        for (long i = 0; i < n; ++i) {
          std::string_view name = c.next_token();
          if (name.empty() && c.next_nonempty_line()) name = c.next_token();  // names wrapped onto the next line
          int kind;
          if (!channel_kind(name, kind))
            c.fail("expected " + std::to_string(n) + " channel names (Xposition ... Zrotation), got " + quote_token(std::string(name)));
          for (int e : ch)
            if (e == kind) c.fail("channel " + std::string(name) + " repeats");
          ch.push_back(kind);
        }
      } else if (k == "motion") {
        if (!stack.empty()) c.fail("expected '}' before MOTION (" + std::to_string(stack.size()) + " still open)");
        done = true;
        break;
      } else {
        c.fail("expected ROOT, JOINT, End Site, OFFSET, CHANNELS, '{', '}' or MOTION, got " + quote_token(std::string(t)));
      }
    }
  }
  if (b.skeleton.joints.empty()) c.fail("expected a ROOT joint before MOTION");
  // Frames: N
  if (!c.next_nonempty_line()) c.fail("expected 'Frames:', got <end of file>");
  {
    std::string_view t = c.next_token();
    if (lower(t) != "frames:") {
      if (lower(t) == "frames" && c.next_token() == ":") {
      } else c.fail("expected 'Frames: N', got " + quote_token(std::string(c.line())));
    }
    const long n = c.integer("the frame count");
    if (n < 0) c.fail("expected a non-negative frame count");
    if (n > 100000000) c.fail("frame count " + std::to_string(n) + " is implausibly large");
    b.frames = int(n);
  }
  if (!c.next_nonempty_line()) c.fail("expected 'Frame Time:', got <end of file>");
  {
    std::string_view t1 = c.next_token(), t2 = c.next_token();
    if (lower(t1) != "frame" || (lower(t2) != "time:" && lower(t2) != "time"))
      c.fail("expected 'Frame Time: seconds', got " + quote_token(std::string(c.line())));
    if (lower(t2) == "time") {
      if (c.next_token() != ":") c.fail("expected 'Frame Time:'");
    }
    b.frame_time = c.number("the frame time in seconds");
    if (!(b.frame_time > 0)) c.fail("expected a positive frame time");
  }
  // layout
  b.first_channel.resize(b.skeleton.size());
  for (int j = 0; j < b.skeleton.size(); ++j) {
    b.first_channel[j] = b.num_channels;
    b.num_channels += int(b.channels[j].size());
  }
  // frames
  const int C = b.num_channels;
  // every value takes at least two characters: a declared count the text cannot hold is a
  // truncated (or lying) file, found before allocating for it
  if (double(b.frames) * C * 2 > double(text.size()))
    c.fail("expected " + std::to_string(b.frames) + " frames of " + std::to_string(C) + " values (Frames:), but the file is only " +
           std::to_string(text.size()) + " bytes (truncated file?)");
  b.values.resize(size_t(b.frames) * C);
  for (int t = 0; t < b.frames; ++t) {
    if (!c.next_nonempty_line())
      c.fail("expected " + std::to_string(b.frames) + " frame lines (Frames:), got " + std::to_string(t) + " (truncated file?)");
    double* row = b.values.data() + size_t(t) * C;
    for (int k = 0; k < C; ++k) {
      std::string_view tok = c.next_token();
      double v;
      if (!parse_double(tok, v)) {
        if (tok.empty()) c.fail("expected " + std::to_string(C) + " values in frame " + std::to_string(t) + ", got " + std::to_string(k));
        c.fail("expected a finite number (value " + std::to_string(k + 1) + " of " + std::to_string(C) + "), got " +
               quote_token(std::string(tok)));
      }
      row[k] = v;
    }
    if (!c.line_done()) c.fail("expected " + std::to_string(C) + " values in frame " + std::to_string(t) + ", got more");
  }
  if (c.next_nonempty_line()) c.fail("expected " + std::to_string(b.frames) + " frame lines (Frames:), got more");
  // units
  if (metres_per_unit > 0) {
    b.metres_per_unit = metres_per_unit;
  } else {
    const double size = skeleton_size(b);
    if (size >= 0.3 && size < 5) b.metres_per_unit = 1;
    else if (size >= 30 && size < 500) b.metres_per_unit = 0.01;
    else if (size >= 500 && size < 5000) b.metres_per_unit = 0.001;
    else
      fail(source + ": cannot guess the length unit from the skeleton size " + std::to_string(size) +
           "; give it (--units m|cm|mm|in)");
    const char* name = b.metres_per_unit == 1 ? "m" : b.metres_per_unit == 0.01 ? "cm" : "mm";
    b.warning = source + ": length unit not given; guessed " + name + " from the skeleton size " +
                std::to_string(size) + " (set it with --units)";
  }
  for (auto& j : b.skeleton.joints) j.offset *= b.metres_per_unit;
  std::vector<double> scale(b.num_channels);
  for (int j = 0; j < b.skeleton.size(); ++j)
    for (size_t i = 0; i < b.channels[j].size(); ++i)
      scale[b.first_channel[j] + i] = b.channels[j][i] < 3 ? b.metres_per_unit : kDeg;
  for (int t = 0; t < b.frames; ++t) {
    double* row = b.values.data() + size_t(t) * C;
    for (int k = 0; k < C; ++k) row[k] *= scale[k];
  }
  b.skeleton.validate();
  return b;
}

SkeletalClip bvh_to_clip(const BvhClip& b) {
  SkeletalClip clip;
  clip.source = b.source;
  clip.skeleton = b.skeleton;
  clip.up_axis = "y";
  Motion& m = clip.motion;
  const int J = b.skeleton.size();
  m.fps = 1.0 / b.frame_time;
  m.resize(b.frames, J);
  bool any_pos = false;
  for (int j = 1; j < J; ++j)
    for (int k : b.channels[j]) any_pos |= k < 3;
  if (any_pos) m.joint_translation.assign(size_t(b.frames) * J, Eigen::Vector3d::Zero());
#pragma omp parallel for schedule(static)
  for (int t = 0; t < b.frames; ++t) {
    const double* row = b.values.data() + size_t(t) * b.num_channels;
    for (int j = 0; j < J; ++j) {
      Eigen::Vector3d tr = b.skeleton.joints[j].offset;
      Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
      const auto& ch = b.channels[j];
      for (size_t i = 0; i < ch.size(); ++i) {
        const double v = row[b.first_channel[j] + i];
        if (ch[i] < 3) tr[ch[i]] = v;
        else q = q * axis_quaternion(ch[i] - 3, v);
      }
      m.at(t, j) = q;
      if (j == 0) m.root_translation[t] = tr;
      else if (any_pos) m.joint_translation[size_t(t) * J + j] = tr;
    }
  }
  return clip;
}

}  // namespace stickbot::data

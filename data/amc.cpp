#include "data/amc.h"

#include <unordered_map>

#include "data/error.h"
#include "data/rotation.h"
#include "data/text_cursor.h"

namespace stickbot::data {

AmcColumns amc_columns(const AcclaimSkeleton& asf) {
  AmcColumns c;
  c.root_first = 0;
  c.total = int(asf.root_order.size());
  for (const auto& b : asf.bones) {
    c.first.push_back(c.total);
    c.total += int(b.dofs.size());
  }
  return c;
}

SkeletalClip read_amc(const std::string& path, const AcclaimSkeleton& asf, double fps, std::vector<double>* raw) {
  return parse_amc(path, read_file(path), asf, fps, raw);
}

SkeletalClip parse_amc(const std::string& source, const std::string& text, const AcclaimSkeleton& asf, double fps,
                       std::vector<double>* raw_out) {
  if (!(fps > 0)) fail(source + ": expected a positive frame rate, got " + std::to_string(fps));
  const AmcColumns cols = amc_columns(asf);
  const int B = int(asf.bones.size());
  // the order of the names as they appear per frame, learned from the first frame, makes the
  // name lookup one comparison per line
  std::unordered_map<std::string, int> by_name;
  for (int i = 0; i < B; ++i) by_name[asf.bones[i].name] = i;
  const double angle = asf.degrees ? kDeg : 1.0;
  std::vector<double> scale_of(cols.total, angle);
  for (size_t i = 0; i < asf.root_order.size(); ++i)
    if (asf.root_order[i] >= AcclaimDof::TX) scale_of[i] = 1.0;  // translations stay in file units here
  std::vector<int> expected;  // bone index (-1 root) of each line of a frame, learned
  std::vector<double> values;
  std::vector<char> seen(B + 1, 0);
  TextCursor c(source, text);
  bool fully = false;
  long frames = 0;
  bool have = c.next_nonempty_line();
  while (have) {  // header up to the first frame number
    std::string_view t = c.next_token();
    if (t[0] == '#') { have = c.next_nonempty_line(); continue; }
    if (t[0] == ':') {
      const std::string k = lower(t);
      if (k == ":fully-specified") fully = true;
      else if (k == ":degrees" && !asf.degrees) c.fail("AMC says :DEGREES but its ASF says angle rad");
      else if (k == ":radians" && asf.degrees) c.fail("AMC says :RADIANS but its ASF says angle deg");
      have = c.next_nonempty_line();
      continue;
    }
    c.rewind_line();
    break;
  }
  int line_in_frame = 0;
  bool learning = true;
  auto finish_frame = [&](long frame_line) {
    if (fully) {
      if (!seen[0]) fail_at_line(source, frame_line, "frame " + std::to_string(frames) + " has no 'root' line (:FULLY-SPECIFIED)");
      for (int b = 0; b < B; ++b)
        if (!asf.bones[b].dofs.empty() && !seen[b + 1])
          fail_at_line(source, frame_line, "frame " + std::to_string(frames) + " has no line for bone '" + asf.bones[b].name +
                                               "' (:FULLY-SPECIFIED)");
    }
  };
  long frame_line = 0;
  while (have) {
    // a frame number
    long number;
    {
      std::string_view t = c.next_token();
      if (!parse_long(t, number) || !c.line_done())
        c.fail("expected a frame number, got " + quote_token(std::string(c.line())));
      if (number != frames + 1 && frames == 0 && number < 0) c.fail("expected a positive frame number");
    }
    frame_line = c.line_number();
    ++frames;
    values.resize(size_t(frames) * cols.total, 0.0);
    double* row = values.data() + size_t(frames - 1) * cols.total;
    std::fill(seen.begin(), seen.end(), 0);
    line_in_frame = 0;
    while ((have = c.next_nonempty_line())) {
      std::string_view name = c.next_token();
      int bone = -2;  // -1 root
      if (!learning && line_in_frame < int(expected.size())) {
        const int e = expected[line_in_frame];
        if (e < 0 ? name == "root" : name == asf.bones[e].name) bone = e;
      }
      if (bone == -2) {
        if (name == "root") {
          bone = -1;
        } else {
          long dummy;
          if (parse_long(name, dummy) && c.line_done()) {  // the next frame number
            c.rewind_line();
            break;
          }
          auto it = by_name.find(std::string(name));
          if (it == by_name.end())
            c.fail("expected a bone name of " + asf.source + " or a frame number, got " + quote_token(std::string(name)));
          bone = it->second;
        }
      }
      if (learning) expected.push_back(bone);
      ++line_in_frame;
      if (seen[bone + 1]) c.fail("bone '" + std::string(name) + "' appears twice in frame " + std::to_string(frames));
      seen[bone + 1] = 1;
      const int first = bone < 0 ? cols.root_first : cols.first[bone];
      const int n = bone < 0 ? int(asf.root_order.size()) : int(asf.bones[bone].dofs.size());
      for (int k = 0; k < n; ++k) {
        std::string_view t = c.next_token();
        double v;
        if (!parse_double(t, v))
          c.fail("expected " + std::to_string(n) + " finite values for '" + std::string(name) + "', got " +
                 (t.empty() ? std::to_string(k) + " values" : quote_token(std::string(t))));
        row[first + k] = v * scale_of[first + k];
      }
      if (!c.line_done()) c.fail("expected " + std::to_string(n) + " values for '" + std::string(name) + "', got more");
    }
    learning = false;
    finish_frame(frame_line);
  }
  if (frames == 0) fail(source + ": expected AMC frames (a frame number line, then bone lines), found none");

  // values -> motion
  SkeletalClip clip;
  clip.source = source;
  clip.up_axis = "y";
  clip.skeleton = acclaim_skeleton(asf);
  Motion& m = clip.motion;
  m.fps = fps;
  m.resize(int(frames), clip.skeleton.size());
  std::vector<Eigen::Quaterniond> C(B), Ci(B);
  for (int b = 0; b < B; ++b) {
    C[b] = Eigen::Quaterniond(acclaim_axis_matrix(asf.bones[b]));
    Ci[b] = C[b].conjugate();
  }
  double orient[3];
  for (int i = 0; i < 3; ++i) orient[i] = asf.root_orientation[asf.root_axis_order[i]];
  const Eigen::Quaterniond R0 = compose_euler(asf.root_axis_order.data(), orient, 3, false);
  // root rotation columns in the root axis order
  int root_rot_col[3] = {-1, -1, -1}, root_tr_col[3] = {-1, -1, -1};
  for (size_t i = 0; i < asf.root_order.size(); ++i) {
    const int d = int(asf.root_order[i]);
    if (d <= 2) root_rot_col[d] = int(i);
    else if (d <= 5) root_tr_col[d - 3] = int(i);
  }
  const double mpu = asf.metres_per_unit;
#pragma omp parallel for schedule(static)
  for (long t = 0; t < frames; ++t) {
    const double* row = values.data() + size_t(t) * cols.total;
    double ang[3];
    for (int i = 0; i < 3; ++i) {
      const int col = root_rot_col[asf.root_axis_order[i]];
      ang[i] = col < 0 ? 0.0 : row[col];
    }
    m.at(int(t), 0) = R0 * compose_euler(asf.root_axis_order.data(), ang, 3, false);
    Eigen::Vector3d tr = asf.root_position;
    for (int i = 0; i < 3; ++i)
      if (root_tr_col[i] >= 0) tr[i] += row[root_tr_col[i]];
    m.root_translation[t] = tr * mpu;
    for (int b = 0; b < B; ++b) {
      const auto& dofs = asf.bones[b].dofs;
      int axes[3];
      const int n = int(dofs.size());
      for (int k = 0; k < n; ++k) axes[k] = int(dofs[k]);
      const Eigen::Quaterniond M = compose_euler(axes, row + cols.first[b], n, false);
      m.at(int(t), b + 1) = (C[b] * M * Ci[b]).normalized();
    }
  }
  if (raw_out) *raw_out = std::move(values);
  return clip;
}

}  // namespace stickbot::data

#include "data/asf.h"

#include <cmath>
#include <unordered_map>

#include "data/error.h"
#include "data/rotation.h"
#include "data/text_cursor.h"

namespace stickbot::data {

namespace {

bool parse_axis_order(std::string_view s, std::array<int, 3>& out) {
  if (s.size() != 3) return false;
  bool used[3] = {false, false, false};
  for (int i = 0; i < 3; ++i) {
    const char c = char(s[i] | 0x20);
    if (c < 'x' || c > 'z') return false;
    out[i] = c - 'x';
    if (used[out[i]]) return false;
    used[out[i]] = true;
  }
  return true;
}

bool parse_dof(std::string_view s, AcclaimDof& d) {
  const std::string l = lower(s);
  static const std::unordered_map<std::string, AcclaimDof> m = {
      {"rx", AcclaimDof::RX}, {"ry", AcclaimDof::RY}, {"rz", AcclaimDof::RZ}, {"tx", AcclaimDof::TX},
      {"ty", AcclaimDof::TY}, {"tz", AcclaimDof::TZ}, {"l", AcclaimDof::L}};
  auto it = m.find(l);
  if (it == m.end()) return false;
  d = it->second;
  return true;
}

// "(-160.0 20.0)" possibly split as "(-160.0", "20.0)" or "(", "-160", "20", ")".
std::pair<double, double> parse_limit(TextCursor& c) {
  const std::string text(c.rest());
  std::string cleaned;
  for (char ch : text) cleaned += (ch == '(' || ch == ')') ? ' ' : ch;
  double v[2];
  size_t pos = 0;
  for (int k = 0; k < 2; ++k) {
    while (pos < cleaned.size() && (cleaned[pos] == ' ' || cleaned[pos] == '\t')) ++pos;
    size_t e = pos;
    while (e < cleaned.size() && cleaned[e] != ' ' && cleaned[e] != '\t') ++e;
    const std::string_view tok(cleaned.data() + pos, e - pos);
    const std::string l = lower(tok);
    if (l == "-inf" || l == "inf" || l == "+inf") {
      v[k] = (l[0] == '-') ? -INFINITY : INFINITY;
    } else if (!parse_double(tok, v[k])) {
      c.fail("expected a limit '(min max)', got " + quote_token(text));
    }
    pos = e;
  }
  return {v[0], v[1]};
}

}  // namespace

int AcclaimSkeleton::find(const std::string& name) const {
  for (size_t i = 0; i < bones.size(); ++i)
    if (bones[i].name == name) return int(i);
  return -1;
}

AcclaimSkeleton read_asf(const std::string& path, double metres_per_unit) {
  return parse_asf(path, read_file(path), metres_per_unit);
}

AcclaimSkeleton parse_asf(const std::string& source, const std::string& text, double metres_per_unit) {
  AcclaimSkeleton asf;
  asf.source = source;
  TextCursor c(source, text);
  std::vector<AcclaimBone> bones;  // file order
  std::vector<std::pair<std::string, std::vector<std::string>>> hierarchy;
  std::vector<long> hierarchy_lines;
  bool have_bonedata = false, have_hierarchy = false, have_root = false;
  std::string section;
  const double deg = kDeg;
  auto angle_scale = [&] { return asf.degrees ? deg : 1.0; };
  bool have_line = c.next_nonempty_line();
  while (have_line) {
    std::string_view first = c.next_token();
    if (first[0] == '#') {
      have_line = c.next_nonempty_line();
      continue;
    }
    if (first[0] == ':') {
      section = lower(first);
      if (section == ":version" || section == ":name" || section == ":documentation") {
        // free text until the next keyword line
      } else if (section == ":units") {
      } else if (section == ":root") {
        have_root = true;
      } else if (section == ":bonedata") {
        have_bonedata = true;
      } else if (section == ":hierarchy") {
        have_hierarchy = true;
      } else {
        // unknown sections (e.g. :skin) are skipped
      }
      have_line = c.next_nonempty_line();
      continue;
    }
    const std::string key = lower(first);
    if (section == ":units") {
      if (key == "mass") asf.mass_unit = c.number("mass unit");
      else if (key == "length") {
        asf.length_unit = c.number("length unit");
        if (asf.length_unit <= 0) c.fail("expected a positive length unit");
      } else if (key == "angle") {
        const std::string a = lower(c.token("deg or rad"));
        if (a == "deg" || a == "degree" || a == "degrees") asf.degrees = true;
        else if (a == "rad" || a == "radian" || a == "radians") asf.degrees = false;
        else c.fail("expected angle unit deg or rad, got " + quote_token(a));
      }
      have_line = c.next_nonempty_line();
    } else if (section == ":root") {
      if (key == "order") {
        for (std::string_view t = c.next_token(); !t.empty(); t = c.next_token()) {
          AcclaimDof d;
          if (!parse_dof(t, d)) c.fail("expected a root order entry TX TY TZ RX RY RZ, got " + quote_token(std::string(t)));
          asf.root_order.push_back(d);
        }
      } else if (key == "axis") {
        std::string_view t = c.token("root axis order such as XYZ");
        if (!parse_axis_order(t, asf.root_axis_order)) c.fail("expected a root axis order such as XYZ, got " + quote_token(std::string(t)));
      } else if (key == "position") {
        for (int i = 0; i < 3; ++i) asf.root_position[i] = c.number("root position");
      } else if (key == "orientation") {
        for (int i = 0; i < 3; ++i) asf.root_orientation[i] = c.number("root orientation");
      }
      have_line = c.next_nonempty_line();
    } else if (section == ":bonedata") {
      if (key != "begin") c.fail("expected 'begin' of a bone, got " + quote_token(std::string(first)));
      AcclaimBone b;
      b.line = c.line_number();
      bool have_name = false, have_dir = false, have_len = false, ended = false;
      have_line = c.next_nonempty_line();
      while (have_line) {
        const std::string k = lower(c.next_token());
        if (k == "end") {
          ended = true;
          have_line = c.next_nonempty_line();
          break;
        } else if (k == "id") {
          b.id = int(c.integer("bone id"));
        } else if (k == "name") {
          b.name = std::string(c.token("bone name"));
          have_name = true;
        } else if (k == "direction") {
          for (int i = 0; i < 3; ++i) b.direction[i] = c.number("bone direction");
          have_dir = true;
        } else if (k == "length") {
          b.length = c.number("bone length");
          if (b.length < 0) c.fail("expected a non-negative bone length");
          have_len = true;
        } else if (k == "axis") {
          for (int i = 0; i < 3; ++i) b.axis[i] = c.number("bone axis angle");
          std::string_view t = c.token("bone axis order such as XYZ");
          if (!parse_axis_order(t, b.axis_order)) c.fail("expected a bone axis order such as XYZ, got " + quote_token(std::string(t)));
        } else if (k == "dof") {
          for (std::string_view t = c.next_token(); !t.empty(); t = c.next_token()) {
            AcclaimDof d;
            if (!parse_dof(t, d)) c.fail("expected a dof rx ry rz tx ty tz l, got " + quote_token(std::string(t)));
            b.dofs.push_back(d);
          }
        } else if (k == "limits") {
          for (size_t i = 0; i < b.dofs.size(); ++i) {
            if (i > 0) {
              if (!c.next_nonempty_line()) c.fail("expected " + std::to_string(b.dofs.size()) + " limits");
            }
            b.limits.push_back(parse_limit(c));
          }
        } else if (k == "bodymass" || k == "cofmass") {
        } else if (!k.empty() && k[0] == ':') {
          c.fail("expected 'end' of bone '" + b.name + "', got " + quote_token(k));
        }
        have_line = c.next_nonempty_line();
      }
      if (!ended) c.fail("expected 'end' of bone '" + b.name + "', got <end of file>");
      if (!have_name) fail_at_line(source, b.line, "expected a 'name' in this bone");
      if (!have_dir || !have_len) fail_at_line(source, b.line, "expected 'direction' and 'length' in bone '" + b.name + "'");
      const double n = b.direction.norm();
      if (n > 0) b.direction /= n;
      for (auto d : b.dofs)
        if (d > AcclaimDof::RZ)
          fail_at_line(source, b.line, "bone '" + b.name + "': translation/length dofs on bones are not supported");
      if (!b.limits.empty() && b.limits.size() != b.dofs.size())
        fail_at_line(source, b.line, "bone '" + b.name + "': expected one limit per dof");
      bones.push_back(std::move(b));
      continue;
    } else if (section == ":hierarchy") {
      if (key == "begin" || key == "end") {
        have_line = c.next_nonempty_line();
        continue;
      }
      std::vector<std::string> kids;
      for (std::string_view t = c.next_token(); !t.empty(); t = c.next_token()) kids.emplace_back(t);
      hierarchy.push_back({std::string(first), kids});
      hierarchy_lines.push_back(c.line_number());
      have_line = c.next_nonempty_line();
    } else {
      have_line = c.next_nonempty_line();
    }
  }
  if (!have_root) fail(source + ": expected a :root section (is this an ASF file?)");
  if (!have_bonedata) fail(source + ": expected a :bonedata section");
  if (!have_hierarchy) fail(source + ": expected a :hierarchy section");
  if (asf.root_order.empty()) fail(source + ": expected 'order' in :root");

  // degrees -> radians now that :units is known (it may follow the bones in odd files)
  const double as = angle_scale();
  asf.root_orientation *= as;
  for (auto& b : bones) {
    b.axis *= as;
    for (size_t i = 0; i < b.limits.size(); ++i)
      if (b.dofs[i] <= AcclaimDof::RZ) b.limits[i] = {b.limits[i].first * as, b.limits[i].second * as};
  }

  // hierarchy -> topological bone order
  std::unordered_map<std::string, int> by_name;
  for (size_t i = 0; i < bones.size(); ++i) {
    if (!by_name.emplace(bones[i].name, int(i)).second)
      fail_at_line(source, bones[i].line, "bone name '" + bones[i].name + "' repeats");
  }
  std::unordered_map<std::string, std::vector<std::string>> kids_of;
  std::vector<int> parent(bones.size(), -2);
  for (size_t h = 0; h < hierarchy.size(); ++h) {
    const auto& [p, kids] = hierarchy[h];
    if (p != "root" && !by_name.count(p)) fail_at_line(source, hierarchy_lines[h], "unknown bone '" + p + "' in :hierarchy");
    for (const auto& k : kids) {
      auto it = by_name.find(k);
      if (it == by_name.end()) fail_at_line(source, hierarchy_lines[h], "unknown bone '" + k + "' in :hierarchy");
      if (parent[it->second] != -2) fail_at_line(source, hierarchy_lines[h], "bone '" + k + "' has two parents");
      parent[it->second] = (p == "root") ? -1 : by_name[p];
      kids_of[p].push_back(k);
    }
  }
  std::vector<std::string> stack{"root"};
  std::vector<int> order;
  while (!stack.empty()) {  // depth-first, children in file order
    const std::string n = stack.back();
    stack.pop_back();
    if (n != "root") order.push_back(by_name[n]);
    auto it = kids_of.find(n);
    if (it == kids_of.end()) continue;
    for (auto k = it->second.rbegin(); k != it->second.rend(); ++k) stack.push_back(*k);
    if (order.size() > bones.size()) fail(source + ": :hierarchy has a cycle");
  }
  if (order.size() != bones.size()) {
    for (size_t i = 0; i < bones.size(); ++i)
      if (parent[i] == -2) fail_at_line(source, bones[i].line, "bone '" + bones[i].name + "' is not in :hierarchy");
    fail(source + ": :hierarchy has a cycle");
  }
  std::vector<int> new_index(bones.size());
  for (size_t i = 0; i < order.size(); ++i) new_index[order[i]] = int(i);
  for (int old : order) {
    AcclaimBone b = bones[old];
    b.parent = parent[old] < 0 ? -1 : new_index[parent[old]];
    asf.bones.push_back(std::move(b));
  }
  asf.metres_per_unit = metres_per_unit > 0 ? metres_per_unit : 0.0254 / asf.length_unit;
  return asf;
}

Eigen::Matrix3d acclaim_axis_matrix(const AcclaimBone& b) {
  double angles[3];
  for (int i = 0; i < 3; ++i) angles[i] = b.axis[b.axis_order[i]];
  return compose_euler(b.axis_order.data(), angles, 3, false).toRotationMatrix();
}

Skeleton acclaim_skeleton(const AcclaimSkeleton& asf) {
  Skeleton s;
  s.joints.push_back({"root", -1, Eigen::Vector3d::Zero()});
  std::vector<int> joint_of(asf.bones.size());
  std::vector<bool> has_child(asf.bones.size(), false);
  for (size_t i = 0; i < asf.bones.size(); ++i) {
    const AcclaimBone& b = asf.bones[i];
    Joint j;
    j.name = b.name;
    if (b.parent < 0) {
      j.parent = 0;
      j.offset.setZero();
    } else {
      const AcclaimBone& p = asf.bones[b.parent];
      j.parent = joint_of[b.parent];
      j.offset = p.direction * p.length * asf.metres_per_unit;
      has_child[b.parent] = true;
    }
    joint_of[i] = s.size();
    s.joints.push_back(j);
  }
  for (size_t i = 0; i < asf.bones.size(); ++i) {
    if (has_child[i]) continue;
    const AcclaimBone& b = asf.bones[i];
    s.joints.push_back({b.name + "_end", joint_of[i], b.direction * b.length * asf.metres_per_unit});
  }
  s.validate();
  return s;
}

}  // namespace stickbot::data

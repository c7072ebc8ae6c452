#include "infer/retarget/human_from_dataset.h"

#include <algorithm>
#include <map>
#include <stdexcept>

#include "data/dataset.h"
#include "data/keypoint_set.h"

namespace stickbot::infer {

std::string canonical_from_landmark(const std::string& lm) {
  static const std::map<std::string, std::string> direct = {
      {"pelvis", "pelvis"}, {"spine_mid", "spine"}, {"neck", "neck"}, {"head", "head"}, {"head_top", "head_top"},
      {"chest", "chest"},   {"thorax", "chest"}};
  auto it = direct.find(lm);
  if (it != direct.end()) return it->second;
  // "<part>_l" / "<part>_r" -> "l_<part>" with part renames
  if (lm.size() > 2 && (lm.substr(lm.size() - 2) == "_l" || lm.substr(lm.size() - 2) == "_r")) {
    const std::string side = lm.substr(lm.size() - 1), part = lm.substr(0, lm.size() - 2);
    static const std::map<std::string, std::string> parts = {
        {"shoulder", "shoulder"}, {"elbow", "elbow"}, {"wrist", "wrist"}, {"hand", "hand"}, {"thumb", "thumb"},
        {"hip", "hip"},           {"knee", "knee"},   {"ankle", "ankle"}, {"foot_tip", "toe"}, {"toe", "toe"},
        {"big_toe", "toe"}};
    auto p = parts.find(part);
    if (p != parts.end()) return side + "_" + p->second;
  }
  return "";
}

CanonicalLayout canonical_layout(const data::KeypointSet& set, const std::vector<std::string>& keypoint_names) {
  CanonicalLayout out;
  bool has_chest = false;
  for (size_t k = 0; k < keypoint_names.size(); ++k) {
    const int i = set.find(keypoint_names[k]);
    const std::string c = i >= 0 ? canonical_from_landmark(set.keypoints[i].landmark) : std::string();
    if (c.empty()) continue;
    if (std::find(out.names.begin(), out.names.end(), c) != out.names.end()) continue;
    out.names.push_back(c);
    out.column.push_back(int(k));
    has_chest |= c == "chest";
  }
  out.column2 = out.column;
  auto find = [&](const char* n) {
    for (size_t i = 0; i < out.names.size(); ++i)
      if (out.names[i] == n) return int(i);
    return -1;
  };
  auto add_between = [&](const char* name, const char* a, const char* b) {
    const int i = find(a), j = find(b);
    if (find(name) >= 0 || i < 0 || j < 0) return;
    out.names.push_back(name);
    out.column.push_back(out.column[size_t(i)]);
    out.column2.push_back(out.column[size_t(j)]);
  };
  add_between("pelvis", "l_hip", "r_hip");
  if (find("chest") < 0 && find("neck") < 0) add_between("neck", "l_shoulder", "r_shoulder");
  if (!has_chest)
    for (size_t i = 0; i < out.names.size(); ++i)
      if (out.names[i] == "neck") {
        out.names.push_back("chest");
        out.column.push_back(out.column[i]);
        out.column2.push_back(out.column2[i]);
        break;
      }
  return out;
}

HumanMotion human_motion_from_dataset(const std::string& path, const std::string& name) {
  if (name.empty()) throw std::invalid_argument(path + ": a dataset input needs --sequence NAME");
  const data::DatasetAttrs attrs = data::read_dataset_attrs(path);
  const std::vector<std::string> names = data::list_sequences(path);
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string list;
    for (size_t i = 0; i < names.size() && i < 20; ++i) list += (i ? ", " : "") + names[i];
    throw std::invalid_argument(path + ": no sequence '" + name + "' (it has: " + list + (names.size() > 20 ? ", ..." : "") + ")");
  }
  const data::Sequence s = data::read_sequence(path, name, false, false);
  const data::KeypointSet set = data::load_keypoint_set(attrs.keypoint_set.empty() ? s.keypoint_set : attrs.keypoint_set);
  HumanMotion h;
  h.source = path + ":" + name;
  h.fps = s.fps;
  h.frames = s.frames;
  const CanonicalLayout layout = canonical_layout(set, s.keypoint_names);
  h.names = layout.names;
  const std::string up = s.meta.up_axis;
  if (s.keypoints3d.size() != size_t(s.frames) * s.K() * 3)
    throw std::invalid_argument(h.source + ": keypoints3d does not hold frames x keypoints x 3 values");
  std::vector<Eigen::Vector3d> frame(size_t(s.K()));
  for (int t = 0; t < s.frames; ++t) {
    for (int k = 0; k < s.K(); ++k) {
      const float* p = &s.keypoints3d[(size_t(t) * s.K() + k) * 3];
      frame[size_t(k)] = to_z_up(p[0], p[1], p[2], up);
    }
    for (size_t i = 0; i < layout.names.size(); ++i) h.positions.push_back(layout.point(frame.data(), i));
  }
  // The dataset's twist labels are not imported: its keypoint sets carry thumbs and toes, which
  // show the roll directly (the labels' convention is the one HumanMotion::twists uses, see
  // infer/retarget/limb_twist.h, so they could be).
  return h;
}

}  // namespace stickbot::infer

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
  std::vector<int> column;
  bool has_chest = false;
  for (int k = 0; k < s.K(); ++k) {
    const int i = set.find(s.keypoint_names[k]);
    const std::string c = i >= 0 ? canonical_from_landmark(set.keypoints[i].landmark) : std::string();
    if (c.empty()) continue;
    bool dup = false;
    for (const auto& n : h.names) dup |= n == c;
    if (dup) continue;
    h.names.push_back(c);
    column.push_back(k);
    has_chest |= c == "chest";
  }
  if (!has_chest)
    for (size_t i = 0; i < h.names.size(); ++i)
      if (h.names[i] == "neck") h.names.push_back("chest"), column.push_back(column[i]);
  const std::string up = s.meta.up_axis;
  auto z_up = [&](double x, double y, double z) -> Eigen::Vector3d {
    if (up == "y") return {z, x, y};
    if (up == "x") return {y, z, x};
    return {x, y, z};
  };
  if (s.keypoints3d.size() != size_t(s.frames) * s.K() * 3)
    throw std::invalid_argument(h.source + ": keypoints3d does not hold frames x keypoints x 3 values");
  for (int t = 0; t < s.frames; ++t)
    for (int k : column) {
      const float* p = &s.keypoints3d[(size_t(t) * s.K() + k) * 3];
      h.positions.push_back(z_up(p[0], p[1], p[2]));
    }
  // The dataset's twist labels (swing-twist of each segment relative to its parent) are not
  // imported: the maps' "twist" rotates a keypoint-defined reference (e.g. the thumb direction),
  // a different convention, and applying both would count the roll twice.
  return h;
}

}  // namespace stickbot::infer

#include "infer/retarget/human_from_clip.h"

#include <algorithm>
#include <cctype>
#include <map>

#include "data/fk.h"

namespace stickbot::infer {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// canonical -> candidates (lower case), first present wins
const std::vector<std::pair<std::string, std::vector<std::string>>>& candidates() {
  static const std::vector<std::pair<std::string, std::vector<std::string>>> c = {
      {"pelvis", {"root", "hips", "pelvis", "hip"}},
      {"spine", {"upperback", "spine", "spine1"}},
      {"chest", {"thorax", "chest", "spine2", "chest2", "upperchest"}},
      {"neck", {"lowerneck", "neck", "neck1"}},
      {"head_top", {"head_end", "headtop_end", "head_top"}},
      {"l_shoulder", {"lhumerus", "upperarm_l", "leftarm", "l_upperarm", "leftupperarm"}},
      {"r_shoulder", {"rhumerus", "upperarm_r", "rightarm", "r_upperarm", "rightupperarm"}},
      {"l_elbow", {"lradius", "lowerarm_l", "leftforearm", "l_forearm", "leftlowerarm"}},
      {"r_elbow", {"rradius", "lowerarm_r", "rightforearm", "r_forearm", "rightlowerarm"}},
      {"l_wrist", {"lwrist", "hand_l", "lefthand", "l_hand"}},
      {"r_wrist", {"rwrist", "hand_r", "righthand", "r_hand"}},
      {"l_hand", {"lfingers", "hand_l_end", "lefthand_end", "l_hand_end"}},
      {"r_hand", {"rfingers", "hand_r_end", "righthand_end", "r_hand_end"}},
      {"l_thumb", {"lthumb_end", "lthumb"}},
      {"r_thumb", {"rthumb_end", "rthumb"}},
      {"l_hip", {"lfemur", "upperleg_l", "leftupleg", "l_thigh", "leftupperleg"}},
      {"r_hip", {"rfemur", "upperleg_r", "rightupleg", "r_thigh", "rightupperleg"}},
      {"l_knee", {"ltibia", "lowerleg_l", "leftleg", "l_calf", "leftlowerleg"}},
      {"r_knee", {"rtibia", "lowerleg_r", "rightleg", "r_calf", "rightlowerleg"}},
      {"l_ankle", {"lfoot", "foot_l", "leftfoot", "l_foot"}},
      {"r_ankle", {"rfoot", "foot_r", "rightfoot", "r_foot"}},
      {"l_toe", {"ltoes", "toes_l", "lefttoebase", "lefttoe", "l_toe"}},
      {"r_toe", {"rtoes", "toes_r", "righttoebase", "righttoe", "r_toe"}},
  };
  return c;
}

Eigen::Vector3d to_z_up(const Eigen::Vector3d& p, const std::string& up) {
  if (up == "y") return {p.z(), p.x(), p.y()};
  if (up == "x") return {p.y(), p.z(), p.x()};
  return p;
}

}  // namespace

HumanMotion human_motion_from_clip(const data::SkeletalClip& clip) {
  const data::Poses poses = data::forward_kinematics(clip.skeleton, clip.motion);
  std::map<std::string, int> by_name;
  for (int j = 0; j < clip.skeleton.size(); ++j) by_name[lower(clip.skeleton.joints[j].name)] = j;
  HumanMotion h;
  h.source = clip.source;
  h.fps = clip.motion.fps;
  h.frames = clip.motion.frames;
  std::vector<std::pair<int, int>> sources;  // (joint a, joint b): keypoint = mid(a, b), b = a for one joint
  for (const auto& [canon, cands] : candidates()) {
    for (const std::string& c : cands) {
      auto it = by_name.find(c);
      if (it == by_name.end()) continue;
      h.names.push_back(canon);
      sources.push_back({it->second, it->second});
      break;
    }
  }
  // head: middle of the head bone (its start joint and its end)
  auto head = by_name.find("head");
  if (head != by_name.end()) {
    int end = head->second;
    for (const char* e : {"head_end", "headtop_end"})
      if (by_name.count(e)) end = by_name[e];
    h.names.push_back("head");
    sources.push_back({head->second, end});
  }
  h.positions.resize(size_t(h.frames) * h.names.size());
  for (int t = 0; t < h.frames; ++t)
    for (size_t k = 0; k < sources.size(); ++k) {
      const Eigen::Vector3d p = 0.5 * (poses.pos(t, sources[k].first) + poses.pos(t, sources[k].second));
      h.at(t, int(k)) = to_z_up(p, clip.up_axis);
    }
  return h;
}

}  // namespace stickbot::infer

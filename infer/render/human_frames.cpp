#include "infer/render/human_frames.h"

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <stdexcept>

#include "data/fk.h"

namespace stickbot::infer::render {

namespace {

int side_of_landmark(const std::string& lm) {
  auto ends = [&](const char* s) { return lm.size() > 2 && lm.compare(lm.size() - 2, 2, s) == 0; };
  return ends("_l") ? 1 : ends("_r") ? -1 : 0;
}

HumanFrames shell_from_set(const data::KeypointSet& set, int frames, double fps) {
  HumanFrames h;
  h.label = "human (" + set.name + ")";
  h.fps = fps;
  h.frames = frames;
  h.names = set.names();
  h.edges = set.edges;
  for (const auto& k : set.keypoints) h.side.push_back(side_of_landmark(k.landmark));
  h.left_hip = set.left_hip;
  h.right_hip = set.right_hip;
  h.origin = set.origin;
  return h;
}

// Canonical keypoints (infer/retarget/human_motion.h) and their anatomical parents, nearest
// first: an edge goes to the first parent the motion has.
const std::vector<std::pair<std::string, std::vector<std::string>>>& canonical_parents() {
  static const std::vector<std::pair<std::string, std::vector<std::string>>> table = [] {
    std::vector<std::pair<std::string, std::vector<std::string>>> t = {
        {"spine", {"pelvis"}},           {"chest", {"spine", "pelvis"}},     {"neck", {"chest", "spine", "pelvis"}},
        {"head", {"neck", "chest"}},     {"head_top", {"head", "neck"}}};
    for (const std::string s : {"l_", "r_"}) {
      const std::vector<std::pair<std::string, std::vector<std::string>>> side = {
          {s + "shoulder", {"neck", "chest", "spine"}}, {s + "elbow", {s + "shoulder"}},
          {s + "wrist", {s + "elbow", s + "shoulder"}},                 {s + "hand", {s + "wrist", s + "elbow"}},
          {s + "thumb", {s + "wrist", s + "hand"}},     {s + "hip", {"pelvis"}},
          {s + "knee", {s + "hip", "pelvis"}},          {s + "ankle", {s + "knee", s + "hip"}},
          {s + "toe", {s + "ankle", s + "knee"}}};
      t.insert(t.end(), side.begin(), side.end());
    }
    return t;
  }();
  return table;
}

// Source axes -> z up (the retargeter's cyclic permutation); anything but x/y/z is an error.
Eigen::Vector3d to_z_up(const Eigen::Vector3d& p, const std::string& up) {
  if (up == "z") return p;
  if (up == "y") return {p.z(), p.x(), p.y()};
  if (up == "x") return {p.y(), p.z(), p.x()};
  throw std::invalid_argument("up axis '" + up + "': expected x, y or z");
}

}  // namespace

void HumanFrames::validate() const {
  const int K = num_keypoints();
  if (frames <= 0) throw std::invalid_argument(label + ": no frames to render");
  if (!(fps > 0) || !std::isfinite(fps)) throw std::invalid_argument(label + ": frame rate must be positive");
  if (K == 0) throw std::invalid_argument(label + ": no keypoints");
  if (positions.size() != size_t(frames) * K)
    throw std::invalid_argument(label + ": expected frames x keypoints = " + std::to_string(size_t(frames) * K) +
                                " positions, got " + std::to_string(positions.size()));
  if (!side.empty() && int(side.size()) != K) throw std::invalid_argument(label + ": side needs one entry per keypoint");
  for (const auto& [a, b] : edges)
    if (a < 0 || b < 0 || a >= K || b >= K) throw std::invalid_argument(label + ": an edge names a keypoint out of range");
  for (int i : {left_hip, right_hip, origin})
    if (i >= K) throw std::invalid_argument(label + ": hip/origin index out of range");
}

HumanFrames human_frames_from_keypoint_set(const data::KeypointSet& set, const float* keypoints3d, int frames,
                                           double fps, const std::string& up_axis) {
  HumanFrames h = shell_from_set(set, frames, fps);
  const int K = set.size();
  h.positions.resize(size_t(std::max(frames, 0)) * K);
  for (size_t i = 0; i < h.positions.size(); ++i) {
    const float* p = keypoints3d + 3 * i;
    h.positions[i] = to_z_up(Eigen::Vector3d(p[0], p[1], p[2]), up_axis);
  }
  return h;
}

HumanFrames human_frames_from_sequence(const data::Sequence& s, const data::KeypointSet& set) {
  if (s.K() != set.size() || s.keypoints3d.size() != size_t(s.frames) * s.K() * 3)
    throw std::invalid_argument("sequence '" + s.meta.name + "': its keypoints do not match keypoint set '" + set.name + "'");
  HumanFrames h = human_frames_from_keypoint_set(set, s.keypoints3d.data(), s.frames, s.fps, s.meta.up_axis);
  h.label = s.meta.name + " (" + set.name + ")";
  return h;
}

HumanFrames human_frames_from_clip(const data::SkeletalClip& clip, const data::KeypointSet& set,
                                   const data::SkeletonMap& map) {
  const std::vector<data::KeypointRule> rules = data::resolve_keypoints(set, map, clip.skeleton);
  const data::Poses poses = data::forward_kinematics(clip.skeleton, clip.motion);
  std::vector<Eigen::Vector3d> kp;
  data::keypoints_from_poses(poses, rules, kp);
  HumanFrames h = shell_from_set(set, clip.motion.frames, clip.motion.fps);
  h.positions.resize(kp.size());
  for (size_t i = 0; i < kp.size(); ++i) h.positions[i] = to_z_up(kp[i], clip.up_axis);
  return h;
}

HumanFrames human_frames_from_motion(const HumanMotion& m) {
  HumanFrames h;
  h.label = "human";
  h.fps = m.fps;
  h.frames = m.frames;
  h.names = m.names;
  h.positions = m.positions;
  for (const auto& n : m.names) h.side.push_back(n.rfind("l_", 0) == 0 ? 1 : n.rfind("r_", 0) == 0 ? -1 : 0);
  for (const auto& [child, parents] : canonical_parents()) {
    const int c = m.find(child);
    if (c < 0) continue;
    for (const auto& p : parents)
      if (const int i = m.find(p); i >= 0) {
        h.edges.emplace_back(i, c);
        break;
      }
  }
  h.left_hip = m.find("l_hip");
  h.right_hip = m.find("r_hip");
  h.origin = m.find("pelvis");
  return h;
}

HumanFrames aligned_to_robot_world(const HumanFrames& human) {
  human.validate();
  HumanFrames h = human;
  // The first frame with both hips fixes the heading; without hips the figure keeps its own.
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d root = Eigen::Vector3d::Constant(NAN);
  for (int t = 0; t < h.frames; ++t) {
    if (h.left_hip < 0 || h.right_hip < 0) break;
    const Eigen::Vector3d l = h.at(t, h.left_hip), r = h.at(t, h.right_hip);
    Eigen::Vector3d lateral = l - r;
    lateral.z() = 0;
    if (!lateral.allFinite() || lateral.norm() < 1e-6) continue;
    const Eigen::Vector3d facing = lateral.normalized().cross(Eigen::Vector3d::UnitZ());
    R = Eigen::AngleAxisd(-std::atan2(facing.y(), facing.x()), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    root = h.origin >= 0 ? h.at(t, h.origin) : 0.5 * (l + r);
    break;
  }
  if (!root.allFinite()) {  // no hips: centre the first frame's finite points
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (int k = 0; k < h.num_keypoints(); ++k)
      for (int t = 0; t < h.frames && n == 0; ++t)
        if (h.at(t, k).allFinite()) sum += h.at(t, k), ++n;
    root = n ? Eigen::Vector3d(sum / n) : Eigen::Vector3d::Zero();
  }
  double floor = INFINITY;
  for (auto& p : h.positions) {
    p = R * (p - root);
    if (p.allFinite()) floor = std::min(floor, p.z());
  }
  if (!std::isfinite(floor)) throw std::invalid_argument(h.label + ": every keypoint is missing");
  for (auto& p : h.positions) p.z() -= floor;
  return h;
}

}  // namespace stickbot::infer::render

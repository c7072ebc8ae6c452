#include "infer/retarget/auto_map.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "infer/kinematics/forward_kinematics.h"

namespace stickbot::infer {

namespace {

bool structural(const Link& l) { return l.q_index >= 0 && !l.mimic; }

bool wheel(const RobotModel& m, int link) {
  const Link& l = m.links[link];
  return l.type == JointType::Continuous;
}

}  // namespace

LimbDetection detect_limbs(const RobotModel& m) {
  LimbDetection r;
  r.pelvis = 0;
  RobotData d(m);
  forward_kinematics(m, d, Pose{}, m.neutral_configuration());
  const int n = int(m.links.size());
  auto pos = [&](int l) { return d.link_pose[l].p; };
  // reduced tree: nearest structural ancestor
  std::vector<int> up(n, -1), kids(n, 0);
  for (int i = 1; i < n; ++i) {
    int a = m.links[i].parent;
    while (a > 0 && !structural(m.links[a])) a = m.links[a].parent;
    up[i] = structural(m.links[a]) ? a : -1;
  }
  for (int i = 1; i < n; ++i)
    if (structural(m.links[i]) && !wheel(m, i) && up[i] >= 0) ++kids[up[i]];
  std::vector<std::vector<int>> chains;
  for (int i = 1; i < n; ++i) {
    if (!structural(m.links[i]) || kids[i] > 0 || wheel(m, i)) continue;
    std::vector<int> c;
    for (int a = i; a >= 0; a = up[a]) c.push_back(a);
    std::reverse(c.begin(), c.end());
    chains.push_back(c);
  }
  // the unshared tail of each chain
  struct Cand {
    Limb limb;
    double end_z, side;
  };
  std::vector<Cand> cands;
  for (size_t c = 0; c < chains.size(); ++c) {
    size_t first = 0;
    for (size_t k = 0; k < chains[c].size(); ++k) {
      bool shared = false;
      for (size_t o = 0; o < chains.size() && !shared; ++o)
        if (o != c && std::find(chains[o].begin(), chains[o].end(), chains[c][k]) != chains[o].end()) shared = true;
      if (shared) first = k + 1;
    }
    if (first >= chains[c].size()) continue;
    Cand cd;
    cd.limb.found = true;
    cd.limb.links.assign(chains[c].begin() + long(first), chains[c].end());
    cd.limb.start = cd.limb.links.front();
    cd.limb.end = cd.limb.links.back();
    std::vector<double> cum{0};
    for (size_t k = 1; k < cd.limb.links.size(); ++k)
      cum.push_back(cum.back() + (pos(cd.limb.links[k]) - pos(cd.limb.links[k - 1])).norm());
    cd.limb.length = cum.back();
    double best = 1e9;
    for (size_t k = 0; k < cum.size(); ++k)
      if (std::abs(cum[k] - 0.5 * cd.limb.length) < best) best = std::abs(cum[k] - 0.5 * cd.limb.length), cd.limb.middle = cd.limb.links[k];
    cd.end_z = pos(cd.limb.end).z();
    cd.side = pos(cd.limb.start).y();
    cands.push_back(cd);
  }
  const double root_z = pos(0).z();
  std::vector<char> used(cands.size(), 0);
  // legs
  std::vector<int> order(cands.size());
  for (size_t i = 0; i < cands.size(); ++i) order[i] = int(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return cands[a].end_z < cands[b].end_z; });
  for (int i : order) {
    const Cand& c = cands[i];
    if (c.limb.links.size() < 3 || c.end_z > root_z - 0.05) continue;
    Limb& slot = c.side > 0 ? r.left_leg : r.right_leg;
    if (!slot.found) slot = c.limb, used[i] = 1;
  }
  if (!r.has_legs()) {  // one side only is not a pair of legs
    for (size_t i = 0; i < cands.size(); ++i) used[i] = 0;
    r.left_leg = Limb{}, r.right_leg = Limb{};
  }
  // arms: longest per side
  for (int side : {1, -1}) {
    int best = -1;
    for (size_t i = 0; i < cands.size(); ++i) {
      if (used[i] || cands[i].limb.links.size() < 2 || cands[i].side * side <= 1e-3) continue;
      if (best < 0 || cands[i].limb.length > cands[best].limb.length) best = int(i);
    }
    if (best >= 0) (side > 0 ? r.left_arm : r.right_arm) = cands[best].limb, used[best] = 1;
  }
  // torso: common ancestor of the arms' first joints
  if (r.has_arms()) {
    for (int a = m.links[r.left_arm.start].parent; a >= 0; a = m.links[a].parent)
      if (m.is_ancestor(a, r.right_arm.start)) {
        r.torso = a;
        break;
      }
  }
  // head: highest remaining chain end near the mid-plane, else the highest other link
  double hz = -1e9;
  for (size_t i = 0; i < cands.size(); ++i) {
    if (used[i]) continue;
    const Eigen::Vector3d p = pos(cands[i].limb.end);
    if (std::abs(p.y()) < 0.05 && p.z() > hz) hz = p.z(), r.head = cands[i].limb.end;
  }
  if (r.head < 0) {
    auto in_limb = [&](int l) {
      for (const Limb* lb : {&r.left_arm, &r.right_arm, &r.left_leg, &r.right_leg})
        if (lb->found && m.is_ancestor(lb->start, l)) return true;
      return false;
    };
    for (int l = 0; l < n; ++l)
      if (!in_limb(l) && pos(l).z() > hz && std::abs(pos(l).y()) < 0.05) hz = pos(l).z(), r.head = l;
  }
  return r;
}

namespace {

// The head keypoint. A head link above the shoulders carries it. A robot without one (G1: the
// fallback head is a waist link, below the chest, whose 45 cm error to the human head was a third
// of the map's mean error) gets it on the torso, above the shoulders' midpoint by half an arm's
// length (a human's head centre is about that far above the shoulder line), rigid on the chest
// like the shoulders; optional, so inputs without a head keypoint still run.
void add_head(const RobotModel& m, const RobotData& d, const LimbDetection& lb, RetargetMap& map) {
  MapPosition p;
  p.human = "head";
  p.weight = 0.3;
  p.optional = true;
  const Eigen::Vector3d mid =
      lb.has_arms() ? Eigen::Vector3d(0.5 * (d.link_pose[lb.left_arm.start].p + d.link_pose[lb.right_arm.start].p))
                    : Eigen::Vector3d::Zero();
  if (lb.head >= 0 && (lb.torso < 0 || d.link_pose[lb.head].p.z() > mid.z())) {
    p.link = m.links[lb.head].name;
  } else if (lb.torso >= 0) {
    const Pose& torso = d.link_pose[lb.torso];
    p.link = m.links[lb.torso].name;
    p.offset = torso.R.transpose() * (mid + Eigen::Vector3d(0, 0, 0.5 * lb.left_arm.length) - torso.p);
    p.rigid = "chest";
  } else {
    return;
  }
  map.positions.push_back(p);
}

}  // namespace

RetargetMap auto_map(const RobotModel& m, const LimbDetection& lb) {
  if (!lb.has_arms()) throw std::invalid_argument(m.source + ": --auto-map found no pair of arms in the kinematic tree");
  RobotData d(m);
  forward_kinematics(m, d, Pose{}, m.neutral_configuration());
  RetargetMap map;
  map.source = m.source + " (auto-map)";
  map.robot = m.name;
  map.floating_base = lb.has_legs();
  map.scaling = Scaling::PerLimb;
  map.root_human = "pelvis";
  map.root_link = m.links[lb.pelvis].name;
  map.root_weight = 0.3;
  auto add = [&](const std::string& human, int link, double w, const Eigen::Vector3d& off = Eigen::Vector3d::Zero(),
                 const std::string& rigid = "") {
    MapPosition p;
    p.human = human;
    p.link = m.links[link].name;
    p.offset = off;
    p.weight = w;
    p.rigid = rigid;
    map.positions.push_back(p);
  };
  auto axis_in = [&](int link, const Eigen::Vector3d& world) { return Eigen::Vector3d(d.link_pose[link].R.transpose() * world); };
  if (lb.torso >= 0) {
    // chest: the shoulders' midpoint, expressed on the torso link
    const Eigen::Vector3d mid = 0.5 * (d.link_pose[lb.left_arm.start].p + d.link_pose[lb.right_arm.start].p);
    add("chest", lb.torso, 0.5, d.link_pose[lb.torso].R.transpose() * (mid - d.link_pose[lb.torso].p) - Eigen::Vector3d(0, 0, 0.05 * lb.left_arm.length));
    MapDirection up;
    up.name = "torso_up";
    up.link = m.links[lb.torso].name;
    up.from = "pelvis";
    up.to = "chest";
    up.axis = axis_in(lb.torso, Eigen::Vector3d::UnitZ());
    up.weight = 0.3;
    map.directions.push_back(up);
  }
  add_head(m, d, lb, map);
  const char* side[2] = {"l_", "r_"};
  const Limb* arms[2] = {&lb.left_arm, &lb.right_arm};
  for (int s = 0; s < 2; ++s) {
    const Limb& a = *arms[s];
    // shoulders ride on the chest frame, hips on the pelvis frame (see MapPosition::rigid)
    add(std::string(side[s]) + "shoulder", a.start, 0.5, Eigen::Vector3d::Zero(), lb.torso >= 0 ? "chest" : "");
    add(std::string(side[s]) + "elbow", a.middle, 1.0);
    add(std::string(side[s]) + "wrist", a.end, 2.0);
    MapDirection f;
    f.name = std::string(side[s]) + "forearm";
    f.link = m.links[a.end].name;
    f.from = std::string(side[s]) + "elbow";
    f.to = std::string(side[s]) + "wrist";
    const Eigen::Vector3d dir = d.link_pose[a.end].p - d.link_pose[a.middle].p;
    f.axis = dir.norm() > 1e-6 ? axis_in(a.end, dir.normalized()) : Eigen::Vector3d::UnitX();
    f.weight = 0.2;
    map.directions.push_back(f);
  }
  if (lb.has_legs()) {
    const Limb* legs[2] = {&lb.left_leg, &lb.right_leg};
    for (int s = 0; s < 2; ++s) {
      const Limb& l = *legs[s];
      add(std::string(side[s]) + "hip", l.start, 0.5, Eigen::Vector3d::Zero(), "pelvis");
      add(std::string(side[s]) + "knee", l.middle, 1.0);
      add(std::string(side[s]) + "ankle", l.end, 1.0);
      // sole: at the lowest frame below the foot link, else a fraction of the leg length
      double sole_z = -0.06 * l.length;
      for (int k = 0; k < int(m.links.size()); ++k)
        if (k != l.end && m.is_ancestor(l.end, k))
          sole_z = std::min(sole_z, (d.link_pose[l.end].R.transpose() * (d.link_pose[k].p - d.link_pose[l.end].p)).z());
      const Eigen::Vector3d down = d.link_pose[l.end].R.transpose() * Eigen::Vector3d(0, 0, sole_z);
      const double foot = 0.25 * l.length;
      // heel and toe parts, each down with its own keypoint (infer/retarget/retargeter.h)
      const char* part[2] = {"ankle", "toe"};
      const double part_x[2] = {-0.3 * foot, 0.6 * foot};
      for (int p = 0; p < 2; ++p) {
        MapContact c;
        c.link = m.links[l.end].name;
        c.human = {std::string(side[s]) + part[p]};
        for (double y : {-0.15 * foot, 0.15 * foot})
          c.sole.push_back(down + d.link_pose[l.end].R.transpose() * Eigen::Vector3d(part_x[p], y, 0));
        map.contacts.push_back(c);
      }
      // the toe keypoint on the sole's front (when the input has toes), so the foot points where the human's does
      add(std::string(side[s]) + "toe", l.end, 0.3, down + d.link_pose[l.end].R.transpose() * Eigen::Vector3d(part_x[1], 0, 0));
      map.positions.back().optional = true;
    }
    MapDirection lat;
    lat.name = "pelvis_lateral";
    lat.link = m.links[lb.pelvis].name;
    lat.from = "r_hip";
    lat.to = "l_hip";
    lat.axis = axis_in(lb.pelvis, Eigen::Vector3d::UnitY());
    lat.weight = 0.3;
    map.directions.push_back(lat);
    map.balance = true;
    map.touchdown_distance = 0.3;
    map.lift_debounce_s = 0.1;
    map.contact_speed = 0.42;
  }
  return map;
}

}  // namespace stickbot::infer

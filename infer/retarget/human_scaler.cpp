#include "infer/retarget/human_scaler.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "infer/kinematics/forward_kinematics.h"
#include "infer/retarget/limb_twist.h"

namespace stickbot::infer {

namespace {

std::string list(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

HumanScaler::HumanScaler(const RobotModel& model, const RetargetMap& map, const std::vector<std::string>& names,
                         const Eigen::VectorXd& rest_q)
    : model_(model), map_(map) {
  auto find = [&](const std::string& n) {
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return int(i);
    return -1;
  };
  auto require = [&](const std::string& n, const std::string& who) {
    const int i = find(n);
    if (i < 0)
      throw std::invalid_argument(map.source + ": " + who + " needs keypoint '" + n +
                                  "', which the input does not have (it has: " + list(names) + ")");
    return i;
  };
  root_kp_ = require(map.root_human, "root");
  lhip_ = find("l_hip"), rhip_ = find("r_hip"), lsho_ = find("l_shoulder"), rsho_ = find("r_shoulder");
  chest_ = find("chest"), neck_ = find("neck");
  const int P = int(map.positions.size());
  pos_keypoint_.assign(P, -1);
  for (int i = 0; i < P; ++i) {
    const MapPosition& p = map.positions[i];
    pos_keypoint_[i] = p.optional ? find(p.human) : require(p.human, "positions[" + std::to_string(i) + "]");
  }
  // parent of each position: the nearest mapped (and present) ancestor keypoint
  pos_parent_.assign(P, -1);
  auto position_of = [&](const std::string& kp) {
    for (int i = 0; i < P; ++i)
      if (pos_keypoint_[i] >= 0 && map.positions[i].human == kp) return i;
    return -1;
  };
  std::vector<int> depth(P, 0);
  for (int i = 0; i < P; ++i) {
    if (pos_keypoint_[i] < 0) continue;
    std::string a = map.positions[i].parent.empty() ? canonical_parent(map.positions[i].human) : map.positions[i].parent;
    for (int guard = 0; !a.empty() && a != map.root_human && guard < 64; ++guard) {
      const int j = position_of(a);
      if (j >= 0 && j != i) {
        pos_parent_[i] = j;
        break;
      }
      a = canonical_parent(a);
    }
  }
  for (int i = 0; i < P; ++i)
    for (int j = pos_parent_[i], guard = 0; j >= 0 && guard < P; j = pos_parent_[j], ++guard) ++depth[i];
  for (int i = 0; i < P; ++i) order_.push_back(i);
  std::stable_sort(order_.begin(), order_.end(), [&](int a, int b) { return depth[a] < depth[b]; });

  const int D = int(map.directions.size());
  dir_from_.assign(D, -1), dir_to_.assign(D, -1), dir_ofrom_.assign(D, -1), dir_oto_.assign(D, -1), dir_twist_.assign(D, -1);
  dir_limb_.assign(D, -1);
  for (int l = 0; l < kTwistLimbs; ++l) {
    limb_from_[l] = find(twist_limb(l).from);
    limb_to_[l] = find(twist_limb(l).to);
    limb_twist_[l] = -1;
  }
  for (int i = 0; i < D; ++i) {
    const MapDirection& d = map.directions[i];
    const std::string who = "directions[" + std::to_string(i) + "]";
    auto get = [&](const std::string& n) { return d.optional ? find(n) : require(n, who); };
    int f = get(d.from), t = get(d.to), of = -1, ot = -1;
    if (!d.ortho_from.empty()) of = get(d.ortho_from), ot = get(d.ortho_to);
    if (f < 0 || t < 0 || (!d.ortho_from.empty() && (of < 0 || ot < 0))) continue;  // optional, absent
    dir_from_[i] = f, dir_to_[i] = t, dir_ofrom_[i] = of, dir_oto_[i] = ot;
    // twists are optional inputs: absent twist = untwisted reference
    dir_twist_[i] = -1;
  }
  for (size_t c = 0; c < map.contacts.size(); ++c) {
    contact_kp_.emplace_back();
    for (const std::string& h : map.contacts[c].human)
      if (find(h) >= 0) contact_kp_.back().push_back(find(h));
  }
  // A part of a split foot (several contacts on one link) whose keypoints the input lacks (a toe
  // part without toe points) follows the foot's other parts: the foot is then one contact again.
  for (size_t c = 0; c < map.contacts.size(); ++c) {
    if (!contact_kp_[c].empty()) continue;
    for (size_t o = 0; o < map.contacts.size() && contact_kp_[c].empty(); ++o)
      if (map.same_foot(o, c)) contact_kp_[c] = contact_kp_[o];
    if (contact_kp_[c].empty()) require(map.contacts[c].human[0], "contacts[" + std::to_string(c) + "]");
  }
  scale_.assign(P, 1.0);
  work_.assign(P, Eigen::Vector3d::Zero());
  work_pos_.assign(P, Eigen::Vector3d::Zero());
  work_dir_.assign(map.directions.size(), Eigen::Vector3d::Zero());

  // Robot rest pose: feet on the floor (floating base) or the URDF root at the origin.
  RobotData d(model);
  forward_kinematics(model, d, Pose{}, rest_q);
  if (model.floating_base && !map.contacts.empty()) {
    double zmin = 1e9;
    for (const MapContact& c : map.contacts)
      for (const auto& s : c.sole) zmin = std::min(zmin, d.link_pose[c.link_index].act(s).z());
    rest_base_.p.z() = -zmin;
    forward_kinematics(model, d, rest_base_, rest_q);
  }
  robot_point_.resize(P);
  for (int i = 0; i < P; ++i) robot_point_[i] = d.link_pose[map.positions[i].link_index].act(map.positions[i].offset);
  robot_root_ = d.link_pose[map.root_link_index].act(map.root_offset);
  rigid_offset_.assign(P, Eigen::Vector3d::Zero());
  for (int i = 0; i < P; ++i)
    rigid_offset_[i] = robot_point_[i] - (pos_parent_[i] < 0 ? robot_root_ : robot_point_[pos_parent_[i]]);
}

Eigen::Matrix3d HumanScaler::body_frame(const Eigen::Vector3d* k, const Eigen::Matrix3d& R, bool chest) const {
  const int l = chest ? lsho_ : lhip_, r = chest ? rsho_ : rhip_;
  const int top = chest_ >= 0 ? chest_ : neck_;
  if (l < 0 || r < 0 || top < 0) return Eigen::Matrix3d::Identity();
  Eigen::Vector3d y = R * (k[l] - k[r]);
  Eigen::Vector3d z = R * (k[top] - k[root_kp_]);
  if (y.norm() < 1e-9 || z.norm() < 1e-9) return Eigen::Matrix3d::Identity();
  y.normalize();
  z -= z.dot(y) * y;
  if (z.norm() < 1e-9) return Eigen::Matrix3d::Identity();
  z.normalize();
  Eigen::Matrix3d F;
  F.col(0) = y.cross(z);
  F.col(1) = y;
  F.col(2) = z;
  return F;
}

void HumanScaler::set_twist_names(const std::vector<std::string>& twist_names) {
  for (int l = 0; l < kTwistLimbs; ++l) {
    limb_twist_[l] = -1;
    for (size_t k = 0; k < twist_names.size(); ++k)
      if (twist_names[k] == kTwistLimbNames[size_t(l)]) limb_twist_[l] = int(k);
  }
  for (size_t i = 0; i < map_.directions.size(); ++i) {
    dir_twist_[i] = -1;
    dir_limb_[i] = -1;
    if (map_.directions[i].twist.empty()) continue;
    for (size_t k = 0; k < twist_names.size(); ++k)
      if (twist_names[k] == map_.directions[i].twist) dir_twist_[i] = int(k);
    const int limb = find_twist_limb(map_.directions[i].twist);
    if (dir_twist_[i] >= 0 && limb >= 0 && limb_chain_ok(limb)) dir_limb_[i] = limb;
  }
}

bool HumanScaler::limb_chain_ok(int limb) const {
  for (int l = limb; l >= 0; l = twist_limb(l).parent_limb)
    if (limb_from_[l] < 0 || limb_to_[l] < 0) return false;
  const bool chest = twist_limb(limb).chest;
  const int a = chest ? lsho_ : lhip_, b = chest ? rsho_ : rhip_;
  return a >= 0 && b >= 0 && (chest_ >= 0 || neck_ >= 0);
}

Eigen::Matrix3d HumanScaler::limb_frame_of(const Eigen::Vector3d* k, const double* twists, int limb) const {
  const TwistLimb& L = twist_limb(limb);
  const Eigen::Matrix3d parent = L.parent_limb >= 0 ? limb_frame_of(k, twists, L.parent_limb)
                                                    : body_frame(k, Eigen::Matrix3d::Identity(), L.chest);
  const double th = limb_twist_[limb] >= 0 ? twists[limb_twist_[limb]] : 0.0;
  return limb_frame(parent, L.rest_axis, k[limb_to_[limb]] - k[limb_from_[limb]], th);
}

Eigen::Matrix3d HumanScaler::heading(const Eigen::Vector3d* k) const {
  Eigen::Vector3d left = Eigen::Vector3d::Zero();
  if (lhip_ >= 0 && rhip_ >= 0) left = k[lhip_] - k[rhip_];
  if (Eigen::Vector2d(left.x(), left.y()).norm() < 1e-6 && lsho_ >= 0 && rsho_ >= 0) left = k[lsho_] - k[rsho_];
  if (Eigen::Vector2d(left.x(), left.y()).norm() < 1e-6) return Eigen::Matrix3d::Identity();
  const double yaw = std::atan2(left.y(), left.x());
  return Eigen::AngleAxisd(M_PI / 2 - yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

void HumanScaler::calibrate(const Eigen::Vector3d* k) {
  // floor: the lowest contact keypoint (all keypoints when the map has no contacts)
  double floor = 1e9;
  bool any = false;
  for (const auto& c : contact_kp_)
    for (int kp : c) floor = std::min(floor, k[kp].z()), any = true;
  if (!any) {
    for (size_t p = 0; p < map_.positions.size(); ++p)
      if (pos_keypoint_[p] >= 0) floor = std::min(floor, k[pos_keypoint_[p]].z());
    floor = std::min(floor, k[root_kp_].z());
  }
  floor_ = floor;
  align_R_ = heading(k);
  const Eigen::Vector3d r = align_R_ * k[root_kp_];
  align_t_ = Eigen::Vector3d(-r.x(), -r.y(), -floor_);
  human_root_calib_ = aligned(k[root_kp_]);
  pelvis_calib_ = body_frame(k, align_R_, false);
  chest_calib_ = body_frame(k, align_R_, true);

  const int P = int(map_.positions.size());
  auto human_point = [&](int i) { return i < 0 ? human_root_calib_ : aligned(k[pos_keypoint_[i]]); };
  auto robot_point = [&](int i) { return i < 0 ? robot_root_ : robot_point_[i]; };
  double s = 1;
  if (map_.scaling == Scaling::Height) {
    double hr = 0, hh = 0;
    for (int i = 0; i < P; ++i)
      if (pos_keypoint_[i] >= 0) hr = std::max(hr, robot_point_[i].z()), hh = std::max(hh, human_point(i).z());
    s = hh > 1e-6 ? hr / hh : 1;
  } else if (map_.scaling == Scaling::ShoulderWidth) {
    int a = -1, b = -1;
    for (int i = 0; i < P; ++i) {
      if (pos_keypoint_[i] < 0) continue;
      if (map_.positions[i].human == "l_shoulder") a = i;
      if (map_.positions[i].human == "r_shoulder") b = i;
    }
    if (a < 0 || b < 0)
      throw std::invalid_argument(map_.source + ": shoulder_width scaling needs l_shoulder and r_shoulder positions");
    const double hw = (human_point(a) - human_point(b)).norm();
    s = hw > 1e-6 ? (robot_point_[a] - robot_point_[b]).norm() / hw : 1;
  }
  for (int i = 0; i < P; ++i) {
    if (pos_keypoint_[i] < 0) continue;
    if (map_.scaling != Scaling::PerLimb) {
      scale_[i] = map_.scaling == Scaling::None ? 1.0 : s;
      continue;
    }
    const double lh = (human_point(i) - human_point(pos_parent_[i])).norm();
    const double lr = (robot_point(i) - robot_point(pos_parent_[i])).norm();
    scale_[i] = lh > 1e-6 ? lr / lh : 1.0;
  }
  if (map_.scaling == Scaling::PerLimb)
    root_scale_ = human_root_calib_.z() > 1e-6 ? robot_root_.z() / human_root_calib_.z() : 1.0;
  else
    root_scale_ = map_.scaling == Scaling::None ? 1.0 : s;

  // Feet on the floor: shift the root so the lowest scaled foot target of this frame is at the
  // robot's rest foot height (one position per contact: the first on the contact's link that is
  // one of its keypoints).
  root_shift_ = 0;
  if (model_.floating_base && map_.calibrate_feet && !map_.contacts.empty()) {
    Eigen::Vector3d root;
    targets(k, nullptr, work_pos_.data(), work_dir_.data(), root);
    double shift = -1e9;
    for (size_t c = 0; c < map_.contacts.size(); ++c) {
      const int i = contact_position(map_, c, [&](int p) { return pos_keypoint_[p] >= 0; });
      if (i >= 0) shift = std::max(shift, robot_point_[i].z() - work_pos_[i].z());
    }
    if (shift > -1e8) root_shift_ = shift;
  }
}

void HumanScaler::targets(const Eigen::Vector3d* k, const double* twists, Eigen::Vector3d* out_pos,
                          Eigen::Vector3d* out_dir, Eigen::Vector3d& out_root) const {
  Eigen::Matrix3d R = align_R_;
  Eigen::Vector3d t = align_t_;
  if (model_.floating_base) {
    out_root = robot_root_ + root_scale_ * (aligned(k[root_kp_]) - human_root_calib_);
    out_root.z() += root_shift_;
  } else {  // per-frame pelvis heading frame, hung from the robot root
    R = heading(k);
    t = -(R * k[root_kp_]);
    out_root = robot_root_;
  }
  auto a = [&](int kp) { return Eigen::Vector3d(R * k[kp] + t); };
  const Eigen::Vector3d human_root = a(root_kp_);
  // rotations of the human pelvis and chest since calibration (rigid attachments)
  const Eigen::Matrix3d pelvis_rot = body_frame(k, R, false) * pelvis_calib_.transpose();
  const Eigen::Matrix3d chest_rot = body_frame(k, R, true) * chest_calib_.transpose();
  for (int i : order_) {
    if (pos_keypoint_[i] < 0) continue;
    const int p = pos_parent_[i];
    const Eigen::Vector3d& parent_target = p < 0 ? out_root : work_[p];
    const std::string& rigid = map_.positions[i].rigid;
    if (!rigid.empty()) {
      work_[i] = parent_target + (rigid == "chest" ? chest_rot : pelvis_rot) * rigid_offset_[i];
    } else {
      const Eigen::Vector3d parent_human = p < 0 ? human_root : a(pos_keypoint_[p]);
      work_[i] = parent_target + scale_[i] * (a(pos_keypoint_[i]) - parent_human);
    }
    out_pos[i] = work_[i];
  }
  for (size_t i = 0; i < map_.directions.size(); ++i) {
    if (uses_twist(int(i), twists != nullptr)) {
      out_dir[i] = R * limb_reference(limb_frame_of(k, twists, dir_limb_[i]));
      continue;
    }
    if (dir_from_[i] < 0) {
      out_dir[i] = Eigen::Vector3d::Zero();  // inactive (a twist-only direction without twists)
      continue;
    }
    Eigen::Vector3d v = R * (k[dir_to_[i]] - k[dir_from_[i]]);
    if (dir_ofrom_[i] >= 0) {
      Eigen::Vector3d u = R * (k[dir_oto_[i]] - k[dir_ofrom_[i]]);
      const double un = u.norm();
      if (un > 1e-9) {
        u /= un;
        v -= v.dot(u) * u;
      }
    }
    const double n = v.norm();
    out_dir[i] = n > 1e-9 ? Eigen::Vector3d(v / n) : Eigen::Vector3d::Zero();
  }
}

}  // namespace stickbot::infer

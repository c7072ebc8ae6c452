#include "infer/retarget/limb_twist.h"

#include <Eigen/Geometry>

namespace stickbot::infer {

const std::array<const char*, kTwistLimbs> kTwistLimbNames = {"l_upperarm", "r_upperarm", "l_forearm", "r_forearm",
                                                              "l_thigh",    "r_thigh",    "l_shank",   "r_shank"};

namespace {

const std::array<TwistLimb, kTwistLimbs>& table() {
  static const std::array<TwistLimb, kTwistLimbs> t = {{
      {"l_shoulder", "l_elbow", -1, true, Eigen::Vector3d::UnitY()},
      {"r_shoulder", "r_elbow", -1, true, -Eigen::Vector3d::UnitY()},
      {"l_elbow", "l_wrist", 0, true, Eigen::Vector3d::UnitY()},
      {"r_elbow", "r_wrist", 1, true, -Eigen::Vector3d::UnitY()},
      {"l_hip", "l_knee", -1, false, -Eigen::Vector3d::UnitZ()},
      {"r_hip", "r_knee", -1, false, -Eigen::Vector3d::UnitZ()},
      {"l_knee", "l_ankle", 4, false, -Eigen::Vector3d::UnitZ()},
      {"r_knee", "r_ankle", 5, false, -Eigen::Vector3d::UnitZ()},
  }};
  return t;
}

}  // namespace

const TwistLimb& twist_limb(int limb) { return table()[size_t(limb)]; }

int find_twist_limb(const std::string& name) {
  for (int i = 0; i < kTwistLimbs; ++i)
    if (name == kTwistLimbNames[size_t(i)]) return i;
  return -1;
}

std::string twist_name_from_label(const std::string& label) {
  const size_t u = label.rfind('_');
  if (u == std::string::npos || u + 2 != label.size()) return label;
  return label.substr(u + 1) + "_" + label.substr(0, u);
}

Eigen::Matrix3d limb_frame(const Eigen::Matrix3d& parent, const Eigen::Vector3d& rest_axis, const Eigen::Vector3d& direction,
                           double twist) {
  const Eigen::Vector3d w = parent.transpose() * direction;
  // the label's swing: the shortest rotation taking the rest direction to today's (in the parent)
  const Eigen::Quaterniond swing = w.squaredNorm() > 1e-18 ? Eigen::Quaterniond::FromTwoVectors(rest_axis, w)
                                                            : Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond spin(Eigen::AngleAxisd(twist, rest_axis));
  return parent * (swing * spin).toRotationMatrix();
}

}  // namespace stickbot::infer

// tests/infer/urdf_reference.h — an independent forward kinematics for tests: reads joint
// origins (xyz, rpy), axes, types and mimic tags straight from the URDF XML with TinyXML and
// walks a link's chain to the root with plain 4x4 homogeneous matrices. Shares no code with
// infer/ (not urdfdom, not the loader, not forward_kinematics).
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

namespace stickbot::test {

struct RefJoint {
  std::string name, type, parent, child, mimic;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::UnitX();
  double multiplier = 1, offset = 0;
};

class UrdfReference {
 public:
  explicit UrdfReference(const std::string& xml);
  // World 4x4 pose of `link` for joint values by name (missing = 0; mimics follow masters);
  // the root is at `base`.
  Eigen::Matrix4d pose(const std::string& link, const std::map<std::string, double>& q,
                       const Eigen::Matrix4d& base = Eigen::Matrix4d::Identity()) const;
  std::vector<std::string> movable_in_order;  // non-mimic movable joints, document order
  std::vector<std::string> links;

 private:
  std::map<std::string, RefJoint> by_child_;
  std::map<std::string, RefJoint> by_name_;
};

std::string read_text(const std::string& path);

}  // namespace stickbot::test

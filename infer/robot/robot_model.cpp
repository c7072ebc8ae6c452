#include "infer/robot/robot_model.h"

#include <algorithm>
#include <stdexcept>

namespace stickbot::infer {

const char* joint_type_name(JointType t) {
  switch (t) {
    case JointType::Root: return "root";
    case JointType::Fixed: return "fixed";
    case JointType::Revolute: return "revolute";
    case JointType::Continuous: return "continuous";
    case JointType::Prismatic: return "prismatic";
  }
  return "?";
}

int RobotModel::link_index(const std::string& n) const {
  for (size_t i = 0; i < links.size(); ++i)
    if (links[i].name == n) return int(i);
  return -1;
}

int RobotModel::joint_index(const std::string& n) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == n) return int(i);
  return -1;
}

int RobotModel::require_link(const std::string& n) const {
  const int i = link_index(n);
  if (i < 0) throw std::invalid_argument(source + ": robot '" + name + "' has no link named '" + n + "'");
  return i;
}

int RobotModel::require_joint(const std::string& n) const {
  const int i = joint_index(n);
  if (i < 0)
    throw std::invalid_argument(source + ": robot '" + name + "' has no independent movable joint named '" + n + "'");
  return i;
}

bool RobotModel::is_ancestor(int ancestor, int link) const {
  for (int l = link; l >= 0; l = links[l].parent)
    if (l == ancestor) return true;
  return false;
}

Eigen::VectorXd RobotModel::neutral_configuration() const {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nq());
  for (int i = 0; i < nq(); ++i) {
    const Joint& j = joints[i];
    if (j.bounded) q[i] = std::clamp(0.0, j.lower, j.upper);
  }
  return q;
}

void RobotModel::finalize() {
  if (links.empty()) throw std::invalid_argument(source + ": robot has no links");
  if (links[0].parent != -1) throw std::invalid_argument(source + ": first link must be the root");
  support_.clear();
  support_start_.assign(links.size() + 1, 0);
  total_mass_ = 0;
  std::vector<int> chain;
  for (size_t i = 0; i < links.size(); ++i) {
    const Link& l = links[i];
    if (i > 0 && (l.parent < 0 || l.parent >= int(i)))
      throw std::invalid_argument(source + ": link '" + l.name + "' is not in topological order");
    if (l.q_index >= nq()) throw std::invalid_argument(source + ": link '" + l.name + "' has a bad joint index");
    total_mass_ += l.mass;
    chain.clear();
    for (int a = int(i); a >= 0; a = links[a].parent)
      if (links[a].q_index >= 0) chain.push_back(a);
    std::reverse(chain.begin(), chain.end());
    support_start_[i] = int(support_.size());
    support_.insert(support_.end(), chain.begin(), chain.end());
  }
  support_start_[links.size()] = int(support_.size());
}

}  // namespace stickbot::infer

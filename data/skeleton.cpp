#include "data/skeleton.h"

#include <unordered_set>

#include "data/error.h"

namespace stickbot::data {

int Skeleton::find(const std::string& name) const {
  for (int i = 0; i < size(); ++i)
    if (joints[i].name == name) return i;
  return -1;
}

int Skeleton::require(const std::string& name, const std::string& where) const {
  const int i = find(name);
  if (i >= 0) return i;
  std::string list;
  for (const auto& j : joints) list += (list.empty() ? "" : ", ") + j.name;
  fail("unknown joint '" + name + "' in " + where + "; available: " + list);
}

std::vector<std::string> Skeleton::names() const {
  std::vector<std::string> n;
  for (const auto& j : joints) n.push_back(j.name);
  return n;
}

std::vector<std::vector<int>> Skeleton::children() const {
  std::vector<std::vector<int>> c(joints.size());
  for (int i = 1; i < size(); ++i) c[joints[i].parent].push_back(i);
  return c;
}

void Skeleton::validate() const {
  if (joints.empty()) fail("skeleton has no joints");
  if (joints[0].parent != -1) fail("skeleton joint 0 ('" + joints[0].name + "') must be the root");
  std::unordered_set<std::string> seen;
  for (int i = 0; i < size(); ++i) {
    if (i > 0 && (joints[i].parent < 0 || joints[i].parent >= i))
      fail("skeleton joint '" + joints[i].name + "' has parent index " + std::to_string(joints[i].parent) +
           "; parents must precede children");
    if (!seen.insert(joints[i].name).second) fail("skeleton joint name '" + joints[i].name + "' repeats");
    if (!joints[i].offset.allFinite()) fail("skeleton joint '" + joints[i].name + "' has a non-finite offset");
  }
}

void Motion::resize(int num_frames, int num_joints) {
  frames = num_frames;
  joints = num_joints;
  root_translation.assign(size_t(num_frames), Eigen::Vector3d::Zero());
  rotation.assign(size_t(num_frames) * num_joints, Eigen::Quaterniond::Identity());
}

}  // namespace stickbot::data

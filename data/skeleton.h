// data/skeleton.h — a joint hierarchy with rest offsets, and a motion on it.
//
// Contract
//   Skeleton: joints in topological order (a parent precedes its children; joint 0 is the root,
//     parent -1). offset = the joint's position in its parent's frame at rest, in metres. At rest
//     (every local rotation identity) every joint frame is parallel to the world frame of the
//     source file; readers bake format-specific rest orientations (Acclaim `axis`) into the motion,
//     so "rest pose" always means "all local rotations identity".
//   Motion: `frames` frames at `fps`. rotation[t * J + j] is joint j's local rotation at frame t
//     (child frame -> parent frame). root_translation[t] is the root position in world (metres).
//     joint_translation, when not empty (BVH position channels on non-root joints), replaces the
//     offsets: joint_translation[t * J + j] for every joint but the root.
//   Names are unique; find() returns -1 for an unknown name, require() fails listing all names.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace stickbot::data {

struct Joint {
  std::string name;
  int parent = -1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
};

struct Skeleton {
  std::vector<Joint> joints;

  int size() const { return int(joints.size()); }
  int find(const std::string& name) const;
  // Index of `name`, or a DataError "unknown joint 'x' in WHERE; available: a, b, ...".
  int require(const std::string& name, const std::string& where) const;
  std::vector<std::string> names() const;
  std::vector<std::vector<int>> children() const;
  // Fails when parents are not topologically ordered or names repeat.
  void validate() const;
};

struct Motion {
  double fps = 0;
  int frames = 0;
  int joints = 0;
  std::vector<Eigen::Vector3d> root_translation;  // frames
  std::vector<Eigen::Quaterniond> rotation;       // frames * joints
  std::vector<Eigen::Vector3d> joint_translation; // empty, or frames * joints

  void resize(int num_frames, int num_joints);
  const Eigen::Quaterniond& at(int t, int j) const { return rotation[size_t(t) * joints + j]; }
  Eigen::Quaterniond& at(int t, int j) { return rotation[size_t(t) * joints + j]; }
};

// A skeleton and its motion together, as readers return them.
struct SkeletalClip {
  Skeleton skeleton;
  Motion motion;
  std::string source;        // file it came from
  std::string up_axis = "y"; // world up of the source: "x", "y" or "z"
};

}  // namespace stickbot::data

// data/keypoint_set.h — named keypoint sets and skeleton/marker maps, loaded from JSON.
//
// Contract
//   A keypoint set (models/keypoints/NAME.json) is an ordered list of keypoints, each naming the
//   anatomical *landmark* it stands for, plus drawing edges, left/right mirror pairs and the
//   normalisation frame (origin, left and right hip keypoints). A map (models/maps/NAME.json)
//   says how each landmark is computed from one skeleton's joints (or a marker set's labels):
//     {"joint": J}                       the joint's position
//     {"joint": J, "offset": [x,y,z]}    plus an offset in metres in J's frame (rotates with J)
//     {"between": [A, B], "t": 0.5}      (1-t) A + t B
//     {"mean": [A, B, ...]}              the centroid
//   and which joints define the 8 limbs' twist labels ("limbs": name -> {segment, parent, from,
//   to, optional "reference": {"axis": [x,y,z], "angle_deg": a}}) and the body's right->left direction at rest ("lateral": {from, to}).
//   `--map none`: the landmarks are the keypoint names themselves (marker tables labelled with
//   the set's names). Names are resolved with resolve_*; an unknown joint fails with the list of
//   available names. Named sets and maps resolve from models/ (see find_model_file).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "data/fk.h"
#include "data/markers.h"
#include "data/skeleton.h"

namespace stickbot::data {

struct Keypoint {
  std::string name, landmark;
  int index = -1;  // the source convention's index (e.g. BlazePose), -1 if none
};

struct KeypointSet {
  std::string name, description;
  std::vector<Keypoint> keypoints;
  std::vector<std::pair<int, int>> edges;
  std::vector<int> mirror;  // keypoint index of the mirrored keypoint (itself when central)
  int origin = -1, left_hip = -1, right_hip = -1;  // normalisation frame; origin -1 = mid-hips
  int size() const { return int(keypoints.size()); }
  int find(const std::string& name) const;
  std::vector<std::string> names() const;
};

struct LandmarkRule {
  std::vector<std::string> sources;
  std::vector<double> weights;
  std::string offset_joint;  // empty: no offset
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
};

// The 8 limbs in label order.
constexpr int kLimbs = 8;
extern const std::array<const char*, kLimbs> kLimbNames;  // upperarm_l, upperarm_r, forearm_l, ...

struct LimbRule {
  std::string segment, parent, from, to;
  // Optional reference pose for the label: a rotation of the segment (its own frame) applied on
  // top of the rest pose, for skeletons whose rest pose is far from a natural one (Bandai's left
  // thigh points up at rest; twist from a ~180 degree swing is ill-conditioned).
  Eigen::Vector3d reference_axis = Eigen::Vector3d::UnitX();
  double reference_angle = 0;  // radians
};

struct SkeletonMap {
  std::string name, description, source_file;
  bool identity = false;  // --map none
  std::vector<std::pair<std::string, LandmarkRule>> landmarks;
  std::array<LimbRule, kLimbs> limbs;
  bool has_limbs = false;
  std::string lateral_from, lateral_to;
  const LandmarkRule* find(const std::string& landmark) const;
};

// models/ folder: $STICKBOT_MODELS, else <dir of the executable>/../models, else the source tree's.
std::string models_dir();
// NAME (no '/' and no ".json") -> models/SUBDIR/NAME.json; otherwise the path itself. Fails when missing.
std::string find_model_file(const std::string& name_or_path, const std::string& subdir);

KeypointSet load_keypoint_set(const std::string& name_or_path);
SkeletonMap load_map(const std::string& name_or_path);  // "none" -> identity map
KeypointSet parse_keypoint_set(const std::string& source, const std::string& json_text);
SkeletonMap parse_map(const std::string& source, const std::string& json_text);

// A compiled rule: keypoint = sum_i w_i P[src_i] + G[offset_joint] * offset.
struct KeypointRule {
  std::vector<int> src;
  std::vector<double> w;
  int offset_joint = -1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
};

// For skeletal sources: joint indices of `skel`.
std::vector<KeypointRule> resolve_keypoints(const KeypointSet& set, const SkeletonMap& map, const Skeleton& skel);
// For marker tables: marker indices (offsets are not allowed, markers have no frame).
std::vector<KeypointRule> resolve_keypoints(const KeypointSet& set, const SkeletonMap& map, const MarkerTable& markers);

// out[(t * K + k)] in metres; NaN when a source point is missing.
void keypoints_from_poses(const Poses& poses, const std::vector<KeypointRule>& rules, std::vector<Eigen::Vector3d>& out);
void keypoints_from_markers(const MarkerTable& m, const std::vector<KeypointRule>& rules, std::vector<Eigen::Vector3d>& out);

}  // namespace stickbot::data

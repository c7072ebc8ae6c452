// infer/render/human_frames.h — the human side of a picture: named 3D keypoints over time,
// with the edges that draw them as a stick figure.
//
// Contract
//   positions[t * K + k]: keypoint k at frame t, metres, z-up world (a source with another up
//   axis is turned by the cyclic permutation the retargeter uses: y-up (x, y, z) -> (z, x, y),
//   x-up (x, y, z) -> (y, z, x), handedness kept). NaN = missing (not drawn).
//   edges: pairs of keypoint indices; side[k]: +1 the subject's left, -1 right, 0 centre (the
//   renderer colours sides differently). left_hip/right_hip/origin: indices used to turn the
//   figure to face +x like the retargeter turns the human (-1 when absent; origin -1 = mid-hips).
//   Builders:
//     from_keypoint_set: a keypoint set (models/keypoints/*.json) and T x K x 3 floats in the
//       source's axes (a dataset's keypoints3d); sides from the landmarks' _l/_r suffixes.
//     from_sequence:     a dataset sequence (data::read_sequence) with its keypoint set.
//     from_clip:         a skeletal clip (BVH, ASF/AMC) through a keypoint set and a skeleton map
//                        (data::resolve_keypoints; fails naming a joint the skeleton lacks).
//     from_motion:       a retargeting input (infer/retarget/human_motion.h, canonical names);
//                        edges join each keypoint to its nearest present anatomical parent.
//   validate() throws std::invalid_argument (no frames, fps <= 0, sizes, edge indices).
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "data/keypoint_set.h"
#include "data/sequence.h"
#include "data/skeleton.h"
#include "infer/retarget/human_motion.h"

namespace stickbot::infer::render {

struct HumanFrames {
  std::string label = "human";
  double fps = 30;
  int frames = 0;
  std::vector<std::string> names;
  std::vector<std::pair<int, int>> edges;
  std::vector<int> side;
  std::vector<Eigen::Vector3d> positions;
  int left_hip = -1, right_hip = -1, origin = -1;

  int num_keypoints() const { return int(names.size()); }
  const Eigen::Vector3d& at(int t, int k) const { return positions[size_t(t) * names.size() + k]; }
  Eigen::Vector3d& at(int t, int k) { return positions[size_t(t) * names.size() + k]; }
  void validate() const;
};

HumanFrames human_frames_from_keypoint_set(const data::KeypointSet& set, const float* keypoints3d, int frames,
                                           double fps, const std::string& up_axis);
HumanFrames human_frames_from_sequence(const data::Sequence& sequence, const data::KeypointSet& set);
HumanFrames human_frames_from_clip(const data::SkeletalClip& clip, const data::KeypointSet& set,
                                   const data::SkeletonMap& map);
HumanFrames human_frames_from_motion(const HumanMotion& motion);

// Turned about z so the figure faces +x at frame 0 (facing = hips' right->left direction x up),
// its frame-0 root above the origin and its lowest point over all frames on z = 0: where the
// retargeter puts the robot, so the two start side by side facing the same way.
HumanFrames aligned_to_robot_world(const HumanFrames& human);

}  // namespace stickbot::infer::render

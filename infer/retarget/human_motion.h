// infer/retarget/human_motion.h — the retargeting input, independent of any file format: a
// sequence of named 3D keypoints plus optional per-limb twist angles.
//
// Contract
//   positions[t * K + k]: keypoint k at frame t, metres, world frame with z up (any heading,
//   any origin; the retargeter aligns the first frame's heading to the robot's +x).
//   twists[t * T + i]: longitudinal rotation of limb twist_names[i] at frame t (radians), or
//   empty: the data layer's swing-twist label (data/labels.h; names l_upperarm, r_upperarm,
//   l_forearm, r_forearm, l_thigh, r_thigh, l_shank, r_shank), i.e. what a rotation model
//   predicts. The retargeter rebuilds the limb's roll from it (infer/retarget/limb_twist.h)
//   for the map directions that name a "twist" (see infer/retarget/retarget_map.h).
//   Canonical keypoint names used by the maps in models/retarget: pelvis, spine, chest, neck,
//   head, head_top, l_/r_ shoulder, elbow, wrist, hand, thumb, hip, knee, ankle, toe.
//   validate() throws std::invalid_argument for non-finite values ("frame 12 keypoint
//   'l_wrist' is NaN"), inconsistent sizes, fps <= 0 or no frames.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace stickbot::infer {

struct HumanMotion {
  std::string source;  // for messages
  double fps = 0;
  int frames = 0;
  std::vector<std::string> names;
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::string> twist_names;
  std::vector<double> twists;

  int num_keypoints() const { return int(names.size()); }
  int find(const std::string& name) const;
  int find_twist(const std::string& name) const;
  const Eigen::Vector3d& at(int t, int k) const { return positions[size_t(t) * names.size() + k]; }
  Eigen::Vector3d& at(int t, int k) { return positions[size_t(t) * names.size() + k]; }
  double twist(int t, int i) const { return twists[size_t(t) * twist_names.size() + i]; }
  void validate() const;
  // Every `step`-th frame (fps divided accordingly), for resampling 120 Hz mocap to 30 Hz.
  HumanMotion decimated(int step) const;
  // Resampled to `fps` by linear interpolation in time (twists too, the shorter way round).
  HumanMotion resampled(double fps) const;
};

}  // namespace stickbot::infer

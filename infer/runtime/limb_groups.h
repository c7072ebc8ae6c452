// infer/runtime/limb_groups.h — which robot joints each human keypoint drives, so the runtime can
// freeze exactly the limbs whose keypoints it lost (issue: "then freeze the affected limbs").
//
// From the map: every task (position, direction, contact) that uses a keypoint acts on a link;
// the movable joints between the robot's trunk and that link form the keypoint's limb, plus
// everything further out on that branch (losing the elbow freezes the whole arm, hand included).
// The trunk is the chain of the link the map's "chest" position drives (the waist); keypoints
// on the trunk itself (chest, head) freeze the trunk joints. The root keypoint (pelvis) drives
// the whole body: losing it means holding the whole pose.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "infer/retarget/retarget_map.h"
#include "infer/robot/robot_model.h"

namespace stickbot::infer {

class LimbGroups {
 public:
  LimbGroups(const RobotModel& model, const RetargetMap& map, const std::vector<std::string>& keypoint_names);

  const std::vector<int>& joints(int keypoint) const { return joints_[size_t(keypoint)]; }
  bool whole_body(int keypoint) const { return whole_[size_t(keypoint)] != 0; }
  // frozen[j] = 1 for the joints of every keypoint with lost[k]; returns true when a whole-body
  // keypoint is lost (then nothing in `frozen` matters: hold everything).
  bool freeze(const uint8_t* lost, uint8_t* frozen) const;

 private:
  int nq_;
  std::vector<std::vector<int>> joints_;
  std::vector<uint8_t> whole_;
};

}  // namespace stickbot::infer

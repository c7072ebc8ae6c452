// infer/runtime/command.h — one joint command as the runtime emits it (docs/formats-stream.md).
//
//   state.q      joint positions, RobotModel q order (URDF document order), radians / metres
//   state.base   floating base pose in the world (identity for fixed-base robots)
//   status       tracking: every keypoint measured this frame; holding: some held or
//                extrapolated (at most hold_frames); frozen: some limbs frozen at their last
//                command (their keypoints are lost); hold: the whole pose held (root keypoint
//                lost, or the frame unusable); timeout: input silence, the last safe pose held
#pragma once

#include "infer/ik/ik_solver.h"

namespace stickbot::infer {

enum class CommandStatus { Tracking, Holding, Frozen, Hold, Timeout };
const char* command_status_name(CommandStatus s);

struct Command {
  double t = 0;      // seconds: the frame's time stamp (or index / fps)
  long index = 0;    // commands emitted so far, from 0
  CommandStatus status = CommandStatus::Tracking;
  IkState state;
  int keypoints_held = 0;  // this frame: keypoints held or extrapolated
  int joints_frozen = 0;
  int clamped = 0;         // values the safety layer changed
  double tracking_error = 0;  // mean distance of the IK's position tasks from their targets (m)
};

}  // namespace stickbot::infer

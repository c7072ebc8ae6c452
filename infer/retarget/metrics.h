// infer/retarget/metrics.h — how well a trajectory follows its targets and how safe it is.
//
// Keys (the same in `--metrics` files and `stickbot retarget --json`):
//   keypoint_err_m_mean / _p95 / per_keypoint_err_m{name: mean}   scaled human target vs robot FK
//   hand_err_m_mean        l_hand/r_hand (else l_wrist/r_wrist) positions
//   end_effector_err_m_mean hands/wrists, ankles/toes and head positions
//   segment_err_rad_mean   angle between each direction task's link axis and its target
//   limit_violations       joint-frames outside the URDF position limits (1e-9 tolerance)
//   velocity_violations    joint-steps with |dq|/dt above the URDF velocity limit (1e-9 tolerance)
//   accel_mean / accel_max, jerk_mean / jerk_max   joint finite differences, rad/s^2, rad/s^3
//   com_inside_support_share, com_margin_m_min/mean   frames with feet in contact (balance maps)
//   foot_slide_m_mean      horizontal sole displacement per frame while in contact
//   solve_us_p50 / p99 (wall clock), solve_cpu_us_p50 / p99 (thread CPU time), frames_per_s,
//   frames, fps
#pragma once

#include <nlohmann/json.hpp>

#include "infer/ik/ik_tasks.h"
#include "infer/retarget/trajectory.h"
#include "infer/robot/robot_model.h"

namespace stickbot::infer {

nlohmann::json compute_metrics(const RobotModel& model, const IkTasks& tasks, const RetargetRecord& record,
                               const Trajectory& trajectory, double solve_seconds);

}  // namespace stickbot::infer

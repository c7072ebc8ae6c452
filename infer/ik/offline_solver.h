// infer/ik/offline_solver.h — whole-sequence retargeting refinement (`stickbot retarget
// --offline`).
//
// Unknowns: every frame's velocity-space step dx_t (base 6 + nq). Cost, Gauss-Newton on all
// frames at once, starting from the per-frame solution:
//   sum_t [ tasks of frame t (same targets and weights as the per-frame IK; contact anchors as
//           position tasks; floor and CoM terms when violated) + posture + damping ]
//   + w_v sum_t |x_t - x_{t-1}|^2 + w_a sum_t |x_{t+1} - 2 x_t + x_{t-1}|^2
// (differences in the tangent space, per frame, so weights are per (rad/frame)^2 and
// (rad/frame^2)^2). The normal equations are block-banded (bandwidth 2 frames); they are
// assembled as a CHOLMOD sparse matrix, analysed once (fill-reducing ordering) and factorised
// numerically at every iteration.
// Hard bounds: after each step joints are clamped into their position limits, locked joints
// held, and a final forward pass clips every step to |q_t - q_{t-1}| <= v_max dt (so the
// result has no limit or velocity violation by construction).
// Errors: std::runtime_error if CHOLMOD fails (not positive definite: cannot happen with
// damping > 0, checked anyway).
#pragma once

#include "infer/ik/ik_tasks.h"
#include "infer/retarget/trajectory.h"
#include "infer/robot/robot_model.h"

namespace stickbot::infer {

struct OfflineSettings {
  int iterations = 6;
  double velocity_weight = 0.01;
  double acceleration_weight = 0.003;
  double damping = 1e-4;
  double posture_weight = 1e-3;
  double contact_weight = 1e6;
  double floor_weight = 1e6;
  double dt = 1.0 / 30;
  double velocity_scale = 0.95;
  double max_step = 0.2;  // trust region per Gauss-Newton step (largest variable change)
  bool balance = false;
  double balance_margin = 0.01;
  double balance_weight = 1e3;
};

// tasks: the task layout (links, local points, weights, sole points, posture, locked) of the
// per-frame solve; targets come from `record`. Refines `trajectory` in place.
void offline_refine(const RobotModel& model, const IkTasks& tasks, const RetargetRecord& record,
                    const OfflineSettings& settings, Trajectory& trajectory);

}  // namespace stickbot::infer

// infer/ik/offline_solver.h — whole-sequence retargeting refinement (`stickbot retarget
// --offline`).
//
// Unknowns: every frame's velocity-space step dx_t (base 6 + nq). Cost, Gauss-Newton on all
// frames at once, starting from the per-frame solution:
//   sum_t [ tasks of frame t (same targets and weights as the per-frame IK; contact anchors as
//           position tasks; floor and CoM terms when violated) + posture + damping ]
//   + w_v sum_t |x_t - x_{t-1}|^2 + w_a sum_t |x_{t+1} - 2 x_t + x_{t-1}|^2
//   + w_j sum_t |x_{t+2} - 3 x_{t+1} + 3 x_t - x_{t-1}|^2                  (jerk)
//   + w_l sum_{t,i} max(0, |q_i,t - q_i,t-1| - m s v_i dt)^2                (velocity limits)
// Differences are in the tangent space, per frame, so w_v, w_a, w_j are per (rad/frame)^2,
// (rad/frame^2)^2, (rad/frame^3)^2 (metres for the base position) and w_l per (rad/frame)^2
// beyond the limit (m = velocity_limit_margin, s = velocity_scale). Each smoothness term is a
// difference operator (DifferenceOperator, add_smoothness_terms); the normal equations are
// block-banded (bandwidth 3 frames), assembled as a CHOLMOD sparse matrix, analysed once
// (fill-reducing ordering) and factorised numerically at every iteration.
// Contacts: a foot in contact is held at its recorded anchors laid flat (the sole outline
// fitted to them by yaw and translation, so a foot anchored while tilted still has a reachable
// target). The floor and CoM terms are one-sided; once active they stay active while within
// 3 mm of their bound (no alternation between iterations). Each step is scaled so that no
// variable moves more than max_step.
// Hard bounds: position limits and locked joints are an active set (a joint the step would take
// past its bound is pinned there by a stiff diagonal term and the system solved again, up to
// limit_rounds more factorisations per iteration; pins whose multiplier changes sign are
// released), then every joint is clamped into its limits; a final forward pass clips every step
// to |q_t - q_{t-1}| <= velocity_scale v_max dt, so the result has no limit or velocity
// violation by construction (the w_l penalty keeps that pass from biting: it costs jerk).
// Errors: std::runtime_error if CHOLMOD fails (not positive definite: cannot happen with
// damping > 0, checked anyway).
#pragma once

#include <vector>

#include "infer/ik/ik_tasks.h"
#include "infer/retarget/trajectory.h"
#include "infer/robot/robot_model.h"

namespace stickbot::infer {

struct OfflineSettings {
  int iterations = 10;
  // smoothing, as RetargetOptions' defaults (tuned on HDM05 clips, issue #6)
  double velocity_weight = 0.01;
  double acceleration_weight = 0.003;
  double jerk_weight = 0.07;
  double velocity_limit_weight = 10;
  double velocity_limit_margin = 0.9;  // the penalty starts at this share of the clipped limit
  double damping = 1e-4;
  double posture_weight = 1e-3;
  double contact_weight = 1e6;
  double floor_weight = 1e6;
  double dt = 1.0 / 30;
  double velocity_scale = 0.95;
  int limit_rounds = 1;  // extra factorisations per iteration to settle the position-limit active set
  double max_step = 0.2;  // trust region per Gauss-Newton step (largest variable change)
  bool balance = false;
  double balance_margin = 0.01;
  double balance_weight = 1e3;
};

// One smoothness term: weight * sum_s |sum_j c[j] x_{s+j}|^2 over every window of c.size()
// consecutive frames (sum_j c[j] = 0: a finite difference).
struct DifferenceOperator {
  double weight = 0;
  std::vector<double> c;
};

// Adds the Gauss-Newton normal-equation part of `ops` at dx = 0 (exposed for tests): diff[t] =
// x_t - x_{t-1} (tangent space, diff[0] unused), band[o].col(t) += the entries between
// variable v of frame t and of frame t + o (o = 0..band.size()-1; each is w c_i c_j, the same for
// every variable), rhs[t] += -(1/2) d(cost)/dx_t. band needs at least as many entries as the
// longest operator. Throws std::invalid_argument otherwise.
void add_smoothness_terms(const std::vector<DifferenceOperator>& ops, const std::vector<Eigen::VectorXd>& diff,
                          std::vector<Eigen::MatrixXd>& band, std::vector<Eigen::VectorXd>& rhs);

// tasks: the task layout (links, local points, weights, sole points, posture, locked) of the
// per-frame solve; targets come from `record`. Refines `trajectory` in place.
void offline_refine(const RobotModel& model, const IkTasks& tasks, const RetargetRecord& record,
                    const OfflineSettings& settings, Trajectory& trajectory);

}  // namespace stickbot::infer

// infer/ik/ik_solver.h — per-frame whole-body inverse kinematics.
//
// Each frame is a few Gauss-Newton steps, warm-started from the previous frame's solution. Each
// step solves the dense inequality QP (infer/ik/inequality_qp.h)
//
//   min_dx  sum_tasks w |J dx - e|^2  +  lambda |x + dx - x_prev|^2  +  sum_i wp_i (q_i + dx_i - qref_i)^2
//           + mu |dx|^2
//   s.t.    q_lo <= q + dx <= q_hi                       joint position limits (hard)
//           |q + dx - q_prev| <= v_max * dt * vel_scale  joint velocity limits (hard)
//           |base + dx_base - base_prev| <= v_base * dt  floating-base speed (per axis, optional)
//           n_e . (c + Jcom_xy dx) <= h_e - margin       balance: one row per support-polygon edge
//
// lambda is HUMROB's temporal term E_r, mu a Levenberg-Marquardt damping that keeps the step
// well-posed at singularities. Balance (legged robots, HUMROB Eq. 27-28): the floor projection
// of the CoM must lie in the support polygon of the feet in contact shrunk by `balance_margin`
// (or in its inscribed circle, as a 12-gon inside it). The polygon edges enter every step as hard
// linear inequalities on the CoM linearised with its Jacobian — not as a penalty, which either
// lets the CoM out or, made sticky, drags the whole pose (tracking) towards a CoM target. When
// the CoM starts a step outside, each edge asks for at most `max_com_step` of inward motion (a
// foot lifting with the CoM far outside is corrected over a few steps instead of wrecking the
// pose); when even that is infeasible under the velocity bounds, the step only keeps the CoM from
// getting worse. Extra steps (`balance_extra_iterations`) run while the CoM is still outside.
// A contact with `support` < 1 is held in place but gives less support: its sole points shrink
// towards the fully supporting feet (weight shifted before the foot lifts).
//
// The floating base (if the model has one) is part of the unknowns; base_speed / base_turn_rate
// bound its motion per frame like the joints' velocity limits (off unless set; offline_refine
// does not keep them).
// State in/out: IkState (base pose + q). solve() does not allocate once constructed.
#pragma once

#include <Eigen/Core>

#include "infer/ik/inequality_qp.h"
#include "infer/ik/ik_tasks.h"
#include "infer/ik/support_polygon.h"
#include "infer/kinematics/jacobian.h"
#include "infer/robot/robot_data.h"

namespace stickbot::infer {

struct IkState {
  Pose base;
  Eigen::VectorXd q;
};

struct IkSettings {
  int max_iterations = 4;
  int first_frame_iterations = 30;  // the first frame starts from an arbitrary pose
  double step_tolerance = 1e-5;   // stop when |dx|_inf is below
  double temporal_weight = 1e-3;  // lambda (per unit of squared rad or m)
  double damping = 1e-4;          // mu
  double dt = 1.0 / 30;           // frame period (s), for velocity limits
  double velocity_scale = 0.95;   // fraction of the URDF velocity limit allowed
  bool enforce_velocity = true;
  double limit_margin = 1e-6;     // keep strictly inside position limits (rad or m)
  // Floating-base speed bounds per world axis from the previous frame (0: unbounded). Without
  // them the pelvis jumps when the support changes (a foot lifts or lands and balance moves the
  // CoM at once): on HDM05 kicks to the G1, up to 14.7 m/s for one frame.
  double base_speed = 0;          // m/s
  double base_turn_rate = 0;      // rad/s
  double max_step = 0.2;          // trust region per Gauss-Newton step (rad, m, base rad)
  // balance
  bool balance = false;
  bool inscribed_circle = false;
  double balance_margin = 0.01;   // m inside the polygon edge
  double balance_weight = 1e3;    // unused per frame (hard constraints); kept for the settings' users
  int balance_extra_iterations = 4;
  double max_com_step = 0.02;     // m of inward CoM motion asked per iteration when outside
  double contact_weight = 1e6;  // contacts dominate: balance must move the body over the feet, not slide them
  double floor_weight = 1e6;
};

struct IkReport {
  int iterations = 0;
  int qp_iterations = 0;
  bool balance_active = false;
  double com_margin = 0;  // signed distance of the CoM floor projection to the region (m), 0 if no balance
  bool com_inside = true;
};

class IkSolver {
 public:
  IkSolver(const RobotModel& model, IkSettings settings);

  // Solves one frame. `state` holds the previous frame's solution on entry (warm start and
  // velocity reference) and this frame's on exit. The first frame: call reset(state) first so
  // the velocity bound does not apply against an arbitrary start.
  IkReport solve(IkTasks& tasks, IkState& state);
  void reset() { first_ = true; }

  const RobotModel& model() const { return model_; }
  const IkSettings& settings() const { return settings_; }
  IkSettings& settings() { return settings_; }
  RobotData& data() { return data_; }  // valid FK of the last solution after solve()

  // Applies a velocity-space step (base linear, base angular in the world frame, dq).
  static void integrate(const RobotModel& model, IkState& state, const Eigen::VectorXd& dx);
  // Builds the support region from the contact tasks on the current FK.
  void build_support(const IkTasks& tasks, SupportPolygon& polygon) const;

 private:
  // H_ += w A^T A, g_ += w A^T e for task rows A (r x cj.cols) on the compact columns of cj.
  template <class Rows, class Residual>
  void add_normal_equations(const CompactJacobian& cj, const Rows& A, const Residual& e, double w);
  void bounds(const IkTasks& tasks, const IkState& state, double radius);
  void build_qp(const IkTasks& tasks, const IkState& state);  // H_, g_ of the tasks at the current FK
  // Balance rows of the QP for the current FK (C_, d_); returns their count and the CoM margin.
  int balance_rows(const IkTasks& tasks, double& margin);

  const RobotModel& model_;
  IkSettings settings_;
  RobotData data_;
  static constexpr int kMaxBalanceRows = 16;
  InequalityQp qp_;
  bool first_ = true;
  IkState prev_;
  Eigen::MatrixXd H_, J3_;                 // J3_: the CoM Jacobian
  Eigen::Matrix<double, 3, Eigen::Dynamic> A3_;  // a direction task's rows on cj_'s columns
  CompactJacobian cj_;
  Eigen::VectorXd g_, lo_, hi_, dx_;
  Eigen::MatrixXd C_;
  Eigen::VectorXd d_;
  SupportPolygon polygon_;
};

}  // namespace stickbot::infer

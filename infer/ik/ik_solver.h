// infer/ik/ik_solver.h — per-frame whole-body inverse kinematics.
//
// Each frame is a few Gauss-Newton steps, warm-started from the previous frame's solution. Each
// step solves the box-constrained QP (infer/ik/box_qp.h)
//
//   min_dx  sum_tasks w |J dx - e|^2  +  lambda |x + dx - x_prev|^2  +  sum_i wp_i (q_i + dx_i - qref_i)^2
//           + mu |dx|^2  (+ balance w_b |Jcom_xy dx - (c* - c)|^2 when the CoM leaves the region)
//   s.t.    q_lo <= q + dx <= q_hi                       joint position limits (hard)
//           |q + dx - q_prev| <= v_max * dt * vel_scale  joint velocity limits (hard)
//
// lambda is HUMROB's temporal term E_r, mu a Levenberg-Marquardt damping that keeps the step
// well-posed at singularities. Balance (legged robots): the floor projection of the CoM must lie
// in the support polygon of the feet in contact shrunk by `balance_margin` (or its inscribed
// circle); when it does not, a CoM task pulls it back inside, and the solver's legs, hips,
// ankles and waist move to satisfy it while the contact feet are held in place (no sliding) and
// kept above the floor.
//
// The floating base (if the model has one) is part of the unknowns; it is not velocity-bounded.
// State in/out: IkState (base pose + q). solve() does not allocate once constructed.
#pragma once

#include <Eigen/Core>

#include "infer/ik/box_qp.h"
#include "infer/ik/ik_tasks.h"
#include "infer/ik/support_polygon.h"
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
  double max_step = 0.2;          // trust region per Gauss-Newton step (rad, m, base rad)
  // balance
  bool balance = false;
  bool inscribed_circle = false;
  double balance_margin = 0.01;   // m inside the polygon edge
  double balance_weight = 1e3;
  int balance_extra_iterations = 4;
  double max_com_step = 0.02;     // m of CoM correction per iteration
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
  void accumulate(const Eigen::MatrixXd& A, const Eigen::VectorXd& e, double w);  // rows of A
  void bounds(const IkTasks& tasks, const IkState& state);
  double balance_check(const IkTasks& tasks, Eigen::Vector2d& target);

  const RobotModel& model_;
  IkSettings settings_;
  RobotData data_;
  BoxQp qp_;
  bool first_ = true;
  IkState prev_;
  Eigen::MatrixXd H_, J6_, J3_, A3_;
  Eigen::VectorXd g_, lo_, hi_, dx_;
  SupportPolygon polygon_;
};

}  // namespace stickbot::infer

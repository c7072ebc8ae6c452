#include "infer/ik/ik_solver.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "infer/kinematics/center_of_mass.h"
#include "infer/kinematics/forward_kinematics.h"
#include "infer/kinematics/jacobian.h"

namespace stickbot::infer {

namespace {

constexpr double kUnbounded = 1e9;

Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

}  // namespace

IkSolver::IkSolver(const RobotModel& model, IkSettings settings)
    : model_(model),
      settings_(settings),
      data_(model),
      qp_(model.nv()),
      H_(model.nv(), model.nv()),
      J6_(6, model.nv()),
      J3_(3, model.nv()),
      A3_(3, model.nv()),
      g_(model.nv()),
      lo_(model.nv()),
      hi_(model.nv()),
      dx_(model.nv()) {
  prev_.q = Eigen::VectorXd::Zero(model.nq());
}

void IkSolver::integrate(const RobotModel& model, IkState& state, const Eigen::VectorXd& dx) {
  const int b = model.base_dofs();
  if (b) {
    state.base.p += dx.head<3>();
    const Eigen::Vector3d w = dx.segment<3>(3);
    const double a = w.norm();
    if (a > 0) {
      state.base.R = Eigen::AngleAxisd(a, w / a).toRotationMatrix() * state.base.R;
      state.base.R = Eigen::Quaterniond(state.base.R).normalized().toRotationMatrix();
    }
  }
  state.q += dx.tail(model.nq());
}

void IkSolver::accumulate(const Eigen::MatrixXd& A, const Eigen::VectorXd& e, double w) {
  H_.noalias() += w * A.transpose() * A;
  g_.noalias() += w * A.transpose() * e;
}

void IkSolver::bounds(const IkTasks& tasks, const IkState& state) {
  const int b = model_.base_dofs();
  lo_.head(b).setConstant(-settings_.max_step);
  hi_.head(b).setConstant(settings_.max_step);
  const double m = settings_.limit_margin;
  for (int i = 0; i < model_.nq(); ++i) {
    const Joint& j = model_.joints[i];
    double lo = j.bounded ? j.lower + m : -kUnbounded, hi = j.bounded ? j.upper - m : kUnbounded;
    if (lo > hi) lo = hi = 0.5 * (j.lower + j.upper);
    if (!first_ && settings_.enforce_velocity && j.velocity > 0) {
      const double step = settings_.velocity_scale * j.velocity * settings_.dt;
      lo = std::max(lo, prev_.q[i] - step);
      hi = std::min(hi, prev_.q[i] + step);
      if (lo > hi) lo = hi = std::clamp(prev_.q[i], lo, hi);  // unreachable when prev is feasible
    }
    if (!tasks.locked.empty() && tasks.locked[i]) lo = hi = std::clamp(tasks.posture[i], lo, hi);
    // the current iterate is feasible; keep 0 inside for numerical safety. The trust region
    // (max_step) keeps each Gauss-Newton step where the linearisation holds, so held feet do
    // not slide through the second-order error of large joint steps.
    lo_[b + i] = std::max(std::min(lo - state.q[i], 0.0), -settings_.max_step);
    hi_[b + i] = std::min(std::max(hi - state.q[i], 0.0), settings_.max_step);
    if (!tasks.locked.empty() && tasks.locked[i]) lo_[b + i] = hi_[b + i] = lo - state.q[i];
  }
}

void IkSolver::build_support(const IkTasks& tasks, SupportPolygon& polygon) const {
  polygon.clear();
  // An anchored foot supports where it is held (its anchors), not where the current iterate
  // has it: otherwise pulling the CoM would drag the feet and their polygon along with it.
  for (const ContactTask& c : tasks.contacts) {
    if (!c.in_contact) continue;
    for (size_t k = 0; k < c.sole_points.size(); ++k)
      polygon.add(c.anchored ? Eigen::Vector2d(c.anchors[k].head<2>())
                             : Eigen::Vector2d(data_.link_pose[c.link].act(c.sole_points[k]).head<2>()));
  }
  polygon.build();
}

double IkSolver::balance_check(const IkTasks& tasks, Eigen::Vector2d& target) {
  build_support(tasks, polygon_);
  if (polygon_.empty()) return 0;
  const Eigen::Vector2d c = data_.com.head<2>();
  if (settings_.inscribed_circle) {
    const Eigen::Vector2d o = polygon_.centre();
    const double r = std::max(0.0, polygon_.inscribed_radius() - settings_.balance_margin);
    const double d = (c - o).norm();
    target = d > r ? Eigen::Vector2d(o + (c - o) * (r / d)) : c;
    return r - d;
  }
  target = polygon_.pull_inside(c, settings_.balance_margin);
  return polygon_.margin(c) - settings_.balance_margin;
}

IkReport IkSolver::solve(IkTasks& tasks, IkState& state) {
  IkReport rep;
  const int b = model_.base_dofs(), nq = model_.nq();
  if (first_) {
    for (int i = 0; i < nq; ++i) {
      const Joint& j = model_.joints[i];
      if (j.bounded) state.q[i] = std::clamp(state.q[i], j.lower + settings_.limit_margin, j.upper - settings_.limit_margin);
    }
  }
  prev_.base = state.base;
  prev_.q = state.q;

  // Contact anchors: a foot that just touched down is held where it is now. On the first frame
  // there is no "now" yet (the start pose is arbitrary): the feet follow their targets, only
  // kept above the floor, and are anchored where that solve puts them.
  forward_kinematics(model_, data_, state.base, state.q);
  auto anchor = [&](ContactTask& c) {
    for (size_t k = 0; k < c.sole_points.size(); ++k) {
      c.anchors[k] = data_.link_pose[c.link].act(c.sole_points[k]);
      c.anchors[k].z() = tasks.floor_z;
    }
    c.anchored = true;
  };
  const bool first_frame = first_;
  for (ContactTask& c : tasks.contacts) {
    if (!c.in_contact || first_frame) {
      c.anchored = false;
      continue;
    }
    if (!c.anchored) anchor(c);
  }

  bool balance_on = false;
  Eigen::Vector2d com_target = Eigen::Vector2d::Zero();
  const int iterations = first_frame ? std::max(settings_.max_iterations, settings_.first_frame_iterations) : settings_.max_iterations;
  // Balance is a one-sided condition: the CoM term is added only in iterations that start with
  // the CoM outside the shrunk region; if the last regular iteration still ends outside, up to
  // `balance_extra_iterations` more are run (the margin gives hysteresis against chattering).
  for (int it = 0; it < iterations + settings_.balance_extra_iterations; ++it) {
    if (it > 0) forward_kinematics(model_, data_, state.base, state.q);
    double balance_margin_now = 1;
    Eigen::Vector2d balance_target = Eigen::Vector2d::Zero();
    if (settings_.balance && !tasks.contacts.empty()) {
      center_of_mass(model_, data_);
      balance_margin_now = balance_check(tasks, balance_target);
    }
    if (it >= iterations && !(balance_margin_now < -settings_.balance_margin)) break;  // extra only while outside the polygon
    H_.setZero();
    g_.setZero();
    for (const PositionTask& t : tasks.positions) {
      if (!t.active || t.weight <= 0) continue;
      point_jacobian(model_, data_, t.link, t.local, J3_);
      const Eigen::Vector3d e = t.target - data_.link_pose[t.link].act(t.local);
      H_.noalias() += t.weight * J3_.transpose() * J3_;
      g_.noalias() += t.weight * J3_.transpose() * e;
    }
    for (const DirectionTask& t : tasks.directions) {
      if (!t.active || t.weight <= 0) continue;
      frame_jacobian(model_, data_, t.link, Eigen::Vector3d::Zero(), J6_);
      const Eigen::Vector3d v = data_.link_pose[t.link].R * t.local_axis;
      // v' = v + w x v = v - [v]x w  =>  residual t - v - (-[v]x) Jw dx
      Eigen::Matrix3d vx;
      vx << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
      A3_.noalias() = -vx * J6_.bottomRows<3>();
      const Eigen::Vector3d e = t.target - v;
      H_.noalias() += t.weight * A3_.transpose() * A3_;
      g_.noalias() += t.weight * A3_.transpose() * e;
    }
    for (const ContactTask& c : tasks.contacts) {
      for (size_t k = 0; k < c.sole_points.size(); ++k) {
        const Eigen::Vector3d x = data_.link_pose[c.link].act(c.sole_points[k]);
        if (c.in_contact && c.anchored) {
          point_jacobian(model_, data_, c.link, c.sole_points[k], J3_);
          const Eigen::Vector3d e = c.anchors[k] - x;
          H_.noalias() += settings_.contact_weight * J3_.transpose() * J3_;
          g_.noalias() += settings_.contact_weight * J3_.transpose() * e;
        } else if (x.z() < tasks.floor_z || c.in_contact) {  // in contact, not anchored yet: flat on the floor
          point_jacobian(model_, data_, c.link, c.sole_points[k], J3_);
          H_.noalias() += settings_.floor_weight * J3_.row(2).transpose() * J3_.row(2);
          g_.noalias() += settings_.floor_weight * (tasks.floor_z - x.z()) * J3_.row(2).transpose();
        }
      }
    }
    // Once the CoM has been outside in this frame the term stays on (holding the CoM where it
    // is once inside): switching it off again lets tracking pull it straight back out, and the
    // iterations oscillate instead of converging.
    if (balance_margin_now < 0 || (balance_on && settings_.balance && !tasks.contacts.empty())) {
      {
        balance_on = true;
        com_target = balance_margin_now < 0 ? balance_target : Eigen::Vector2d(data_.com.head<2>());
        com_jacobian(model_, data_, J3_);
        // at most max_com_step per iteration: when the region is too small to reach (a narrow
        // single foot) the correction degrades gracefully instead of wrecking the pose
        Eigen::Vector2d e = com_target - data_.com.head<2>();
        if (e.norm() > settings_.max_com_step) e *= settings_.max_com_step / e.norm();
        H_.noalias() += settings_.balance_weight * J3_.topRows<2>().transpose() * J3_.topRows<2>();
        g_.noalias() += settings_.balance_weight * J3_.topRows<2>().transpose() * e;
      }
    }
    // posture and temporal terms, damping
    const double lam = first_ ? 0.0 : settings_.temporal_weight;
    for (int i = 0; i < nq; ++i) {
      const double wp = tasks.posture_weight.size() ? tasks.posture_weight[i] : 0.0;
      H_(b + i, b + i) += wp + lam + settings_.damping;
      g_[b + i] += (wp ? wp * (tasks.posture[i] - state.q[i]) : 0.0) + lam * (prev_.q[i] - state.q[i]);
    }
    if (b) {
      const Eigen::Vector3d dp = prev_.base.p - state.base.p;
      const Eigen::Vector3d dr = rotation_vector(prev_.base.R * state.base.R.transpose());
      for (int k = 0; k < 3; ++k) {
        H_(k, k) += lam + settings_.damping;
        H_(3 + k, 3 + k) += lam + settings_.damping;
        g_[k] += lam * dp[k];
        g_[3 + k] += lam * dr[k];
      }
    }
    bounds(tasks, state);
    const int qi = qp_.solve(H_, g_, lo_, hi_, dx_);
    rep.qp_iterations += std::max(qi, 0);
    if (qi < 0) break;
    integrate(model_, state, dx_);
    rep.iterations = it + 1;
    if (dx_.cwiseAbs().maxCoeff() < settings_.step_tolerance) break;
  }
  forward_kinematics(model_, data_, state.base, state.q);
  if (first_frame)
    for (ContactTask& c : tasks.contacts)
      if (c.in_contact) anchor(c);
  if (settings_.balance && !tasks.contacts.empty()) {
    center_of_mass(model_, data_);
    build_support(tasks, polygon_);
    if (!polygon_.empty()) {
      rep.com_margin = polygon_.margin(data_.com.head<2>());
      rep.com_inside = rep.com_margin >= 0;
    }
  }
  rep.balance_active = balance_on;
  first_ = false;
  return rep;
}

}  // namespace stickbot::infer

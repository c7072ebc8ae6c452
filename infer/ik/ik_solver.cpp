#include "infer/ik/ik_solver.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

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

// Every joint before its ancestors, the floating base last: links are in topological order, so
// walking them backwards visits children first. A task's Jacobian is non-zero on its link's
// root path only, so H couples a joint with its ancestors and descendants only, and in this
// order its Cholesky factor has no fill-in (infer/ik/inequality_qp.h).
Eigen::VectorXi elimination_order(const RobotModel& model) {
  const int b = model.base_dofs(), nv = model.nv();
  Eigen::VectorXi order(nv);
  std::vector<char> placed(nv, 0);
  int k = 0;
  for (int l = int(model.links.size()) - 1; l >= 1; --l) {
    const int v = model.links[l].q_index < 0 ? -1 : b + model.links[l].q_index;
    if (v >= 0 && !placed[v]) placed[v] = 1, order[k++] = v;  // a mimic's master: its deepest link's place
  }
  for (int v = b; v < nv; ++v)
    if (!placed[v]) order[k++] = v;  // joints no link moves (none in a valid model)
  for (int v = b - 1; v >= 0; --v) order[k++] = v;
  return order;
}

}  // namespace

IkSolver::IkSolver(const RobotModel& model, IkSettings settings)
    : model_(model),
      settings_(settings),
      data_(model),
      qp_(model.nv(), kMaxBalanceRows),
      H_(model.nv(), model.nv()),
      J3_(3, model.nv()),
      A3_(3, model.nv()),
      cj_(model),
      g_(model.nv()),
      lo_(model.nv()),
      hi_(model.nv()),
      dx_(model.nv()),
      C_(kMaxBalanceRows, model.nv()),
      d_(kMaxBalanceRows) {
  prev_.q = Eigen::VectorXd::Zero(model.nq());
  qp_.set_elimination_order(elimination_order(model));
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

template <class Rows, class Residual>
void IkSolver::add_normal_equations(const CompactJacobian& cj, const Rows& A, const Residual& e, double w) {
  // H += w A^T A, g += w A^T e on the compact columns only. Both triangles of H are kept (the
  // support path's indices are not sorted, and H is symmetric by contract).
  for (int j = 0; j < cj.cols; ++j) {
    const int cjx = cj.index[j];
    const auto aj = A.col(j);
    g_[cjx] += w * aj.dot(e);
    for (int i = 0; i < j; ++i) {
      const double v = w * A.col(i).dot(aj);
      H_(cj.index[i], cjx) += v;
      H_(cjx, cj.index[i]) += v;
    }
    H_(cjx, cjx) += w * aj.squaredNorm();
  }
}

void IkSolver::bounds(const IkTasks& tasks, const IkState& state, double radius) {
  const int b = model_.base_dofs();
  lo_.head(b).setConstant(-radius);
  hi_.head(b).setConstant(radius);
  if (b && !first_ && (settings_.base_speed > 0 || settings_.base_turn_rate > 0)) {
    // the base moves at most base_speed (m/s) and base_turn_rate (rad/s) from the previous
    // frame, per world axis (the turn linearised as a rotation vector), 0 inside as for joints
    const Eigen::Vector3d moved = state.base.p - prev_.base.p;
    const Eigen::Vector3d turned = rotation_vector(state.base.R * prev_.base.R.transpose());
    auto box = [&](int k, double limit, double done) {
      if (limit <= 0) return;
      const double step = limit * settings_.dt;
      lo_[k] = std::max(lo_[k], std::min(-step - done, 0.0));
      hi_[k] = std::min(hi_[k], std::max(step - done, 0.0));
    };
    for (int k = 0; k < 3; ++k) {
      box(k, settings_.base_speed, moved[k]);
      box(3 + k, settings_.base_turn_rate, turned[k]);
    }
  }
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
    lo_[b + i] = std::max(std::min(lo - state.q[i], 0.0), -radius);
    hi_[b + i] = std::min(std::max(hi - state.q[i], 0.0), radius);
    if (!tasks.locked.empty() && tasks.locked[i]) lo_[b + i] = hi_[b + i] = lo - state.q[i];
  }
}

void IkSolver::build_support(const IkTasks& tasks, SupportPolygon& polygon) const {
  polygon.clear();
  // An anchored foot supports where it is held (its anchors), not where the current iterate
  // has it: otherwise pulling the CoM would drag the feet and their polygon along with it.
  auto point = [&](const ContactTask& c, size_t k) {
    return c.anchored ? Eigen::Vector2d(c.anchors[k].head<2>())
                      : Eigen::Vector2d(data_.link_pose[c.link].act(c.sole_points[k]).head<2>());
  };
  // Feet giving partial support shrink towards the centroid of the best-supporting feet.
  double best = -1;
  for (const ContactTask& c : tasks.contacts)
    if (c.in_contact) best = std::max(best, c.support);
  if (best < 0) return polygon.build();
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  int n = 0;
  for (const ContactTask& c : tasks.contacts) {
    if (!c.in_contact || c.support < best) continue;
    for (size_t k = 0; k < c.sole_points.size(); ++k) centre += point(c, k), ++n;
  }
  centre /= double(std::max(n, 1));
  for (const ContactTask& c : tasks.contacts) {
    if (!c.in_contact) continue;
    const double s = c.support >= best ? 1.0 : std::clamp(c.support, 0.0, 1.0);
    for (size_t k = 0; k < c.sole_points.size(); ++k) polygon.add(centre + s * (point(c, k) - centre));
  }
  polygon.build();
}

int IkSolver::balance_rows(const IkTasks& tasks, double& margin) {
  margin = 1;
  build_support(tasks, polygon_);
  if (polygon_.empty()) return 0;
  center_of_mass(model_, data_);
  const Eigen::Vector2d c = data_.com.head<2>();
  if (polygon_.size() < 3) {  // a point or a segment: nothing to be strictly inside of
    margin = polygon_.margin(c);
    return 0;
  }
  com_jacobian(model_, data_, J3_);
  // a polygon too small for the margin is shrunk only half way to its centre
  const double shrink = std::min(settings_.balance_margin, 0.5 * polygon_.inscribed_radius());
  int m = 0;
  auto row = [&](const Eigen::Vector2d& n, double h) {  // n . com <= h (n outward unit normal)
    C_.row(m).noalias() = n.x() * J3_.row(0) + n.y() * J3_.row(1);
    d_[m] = std::max(h - n.dot(c), -settings_.max_com_step);
    ++m;
  };
  if (settings_.inscribed_circle) {
    const Eigen::Vector2d o = polygon_.centre();
    const double r = std::max(0.0, polygon_.inscribed_radius() - shrink);
    margin = r - (c - o).norm();
    constexpr int kSides = 12;  // regular 12-gon inscribed in the circle: inside it is inside the circle
    for (int k = 0; k < kSides; ++k) {
      const double th = (2 * k + 1) * M_PI / kSides;
      const Eigen::Vector2d n(std::cos(th), std::sin(th));
      row(n, n.dot(o) + r * std::cos(M_PI / kSides));
    }
    return m;
  }
  margin = polygon_.margin(c) - shrink;
  for (int i = 0; i < polygon_.size() && m < kMaxBalanceRows; ++i) {
    const Eigen::Vector2d& a = polygon_.vertex(i);
    const Eigen::Vector2d e = polygon_.vertex((i + 1) % polygon_.size()) - a;
    const double len = e.norm();
    if (len < 1e-9) continue;
    const Eigen::Vector2d n(e.y() / len, -e.x() / len);  // counter-clockwise hull: outward
    row(n, n.dot(a) - shrink);
  }
  return m;
}

void IkSolver::build_qp(const IkTasks& tasks, const IkState& state) {
  const int b = model_.base_dofs(), nq = model_.nq();
  H_.setZero();
  g_.setZero();
  for (const PositionTask& t : tasks.positions) {
    if (!t.active || t.weight <= 0) continue;
    compact_jacobian(model_, data_, t.link, t.local, false, cj_);
    const Eigen::Vector3d e = t.target - data_.link_pose[t.link].act(t.local);
    add_normal_equations(cj_, cj_.J.topRows<3>(), e, t.weight);
  }
  for (const DirectionTask& t : tasks.directions) {
    if (!t.active || t.weight <= 0) continue;
    compact_jacobian(model_, data_, t.link, Eigen::Vector3d::Zero(), true, cj_);
    const Eigen::Vector3d v = data_.link_pose[t.link].R * t.local_axis;
    // v' = v + w x v = v - v x w  =>  residual t - v - (w x v), column by column of Jw
    for (int j = 0; j < cj_.cols; ++j) A3_.col(j) = Eigen::Vector3d(cj_.J.col(j).tail<3>()).cross(v);
    const Eigen::Vector3d e = t.target - v;
    add_normal_equations(cj_, A3_, e, t.weight);
  }
  for (const ContactTask& c : tasks.contacts) {
    for (size_t k = 0; k < c.sole_points.size(); ++k) {
      const Eigen::Vector3d x = data_.link_pose[c.link].act(c.sole_points[k]);
      if (c.in_contact && c.anchored) {
        compact_jacobian(model_, data_, c.link, c.sole_points[k], false, cj_);
        const Eigen::Vector3d e = c.anchors[k] - x;
        add_normal_equations(cj_, cj_.J.topRows<3>(), e, settings_.contact_weight);
      } else if (x.z() < tasks.floor_z || c.in_contact) {  // in contact, not anchored yet: flat on the floor
        compact_jacobian(model_, data_, c.link, c.sole_points[k], false, cj_);
        const Eigen::Matrix<double, 1, 1> e(tasks.floor_z - x.z());
        add_normal_equations(cj_, cj_.J.row(2), e, settings_.floor_weight);
      }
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
}

IkReport IkSolver::solve(IkTasks& tasks, IkState& state) {
  IkReport rep;
  const int nq = model_.nq();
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
  const bool balance = settings_.balance && !tasks.contacts.empty();
  const int iterations = first_frame ? std::max(settings_.max_iterations, settings_.first_frame_iterations) : settings_.max_iterations;
  // Up to `balance_extra_iterations` more steps while the CoM is still outside the polygon.
  // Trust region: every step is bounded by max_step per variable (where the linearisation holds,
  // so held feet do not slide through the second-order error of large joint steps). Steps are
  // not undone or shortened by a merit test: with contact weights of 1e6 such a test rejects the
  // good steps too (second-order foot motion, the Maratos effect) and stalls the arms in fast
  // motion; the next step repairs the feet.
  for (int it = 0; it < iterations + settings_.balance_extra_iterations; ++it) {
    if (it > 0) forward_kinematics(model_, data_, state.base, state.q);
    double margin = 1;
    const int rows = balance ? balance_rows(tasks, margin) : 0;
    if (it >= iterations && !(margin < -settings_.balance_margin)) break;
    build_qp(tasks, state);
    bounds(tasks, state, settings_.max_step);
    int qi = qp_.solve(H_, g_, lo_, hi_, C_, d_, rows, dx_);
    if (qi == InequalityQp::kInfeasible) {
      // the velocity bounds cannot move the CoM in that far this step: only keep it from
      // getting worse (dx = 0 is feasible then)
      for (int k = 0; k < rows; ++k) d_[k] = std::max(d_[k], 0.0);
      qi = qp_.solve(H_, g_, lo_, hi_, C_, d_, rows, dx_);
    }
    rep.qp_iterations += std::max(qi, 0);
    if (qi < 0) break;
    if (rows) {
      bool binding = margin < 0;
      for (int k = 0; k < rows && !binding; ++k) binding = qp_.row_multiplier(k) > 0;
      balance_on |= binding;
    }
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

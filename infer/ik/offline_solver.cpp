#include "infer/ik/offline_solver.h"

#include <cholmod.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "infer/ik/ik_solver.h"
#include "infer/ik/support_polygon.h"
#include "infer/kinematics/center_of_mass.h"
#include "infer/kinematics/forward_kinematics.h"
#include "infer/kinematics/jacobian.h"

namespace stickbot::infer {

namespace {

Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

// Tangent-space difference a - b of two frames' states.
Eigen::VectorXd difference(const RobotModel& m, const Trajectory& tr, int a, int b) {
  Eigen::VectorXd d(m.nv());
  const int nb = m.base_dofs();
  if (nb) {
    d.head<3>() = tr.base[a].p - tr.base[b].p;
    d.segment<3>(3) = rotation_vector(tr.base[a].R * tr.base[b].R.transpose());
  }
  d.tail(m.nq()) = tr.q.col(a) - tr.q.col(b);
  return d;
}

constexpr int kBand = 3;  // frames coupled by the widest difference operator (jerk)
// One-sided terms (sole point above the floor, CoM inside the support polygon) are penalties
// while violated. Once active they stay active while within these distances of their bound, so
// the Gauss-Newton iterations do not alternate between pushing a point to the bound and letting
// the other terms pull it back through (m).
constexpr double kStickyFloor = 0.003, kStickyBalance = 0.003;
constexpr double kPin = 1e9;  // diagonal weight pinning a joint at a bound (contacts are 1e6)
constexpr char kPinLower = 1, kPinUpper = 2, kPinHeld = 3;

// The smoothness terms as difference operators over consecutive frames.
std::vector<DifferenceOperator> smoothness_operators(const OfflineSettings& s) {
  return {{s.velocity_weight, {-1, 1}}, {s.acceleration_weight, {1, -2, 1}}, {s.jerk_weight, {-1, 3, -3, 1}}};
}

// RAII for CHOLMOD's common block.
struct Cholmod {
  cholmod_common c;
  Cholmod() {
    cholmod_start(&c);
    // The system is block-banded: a simplicial LDL' is exact and fast, and avoids the
    // supernodal path's BLAS calls (whose OpenMP threads spin on a shared 2-core machine).
    c.supernodal = CHOLMOD_SIMPLICIAL;
  }
  ~Cholmod() { cholmod_finish(&c); }
};

// RAII for one CHOLMOD object: freed by its cholmod_free_* when the holder goes, so every error
// path is a plain throw.
template <class T, int (*Free)(T**, cholmod_common*)>
struct Held {
  T* p = nullptr;
  cholmod_common* c;
  explicit Held(Cholmod& cm, T* q = nullptr) : p(q), c(&cm.c) {}
  Held(const Held&) = delete;
  Held& operator=(const Held&) = delete;
  ~Held() { reset(); }
  void reset(T* q = nullptr) {
    if (p) Free(&p, c);
    p = q;
  }
  T* get() const { return p; }
  T* operator->() const { return p; }
  // Throws when CHOLMOD returned no object (out of memory).
  void require(const char* what) const {
    if (!p) throw std::runtime_error(std::string("offline solve: CHOLMOD could not allocate ") + what);
  }
};
using HeldTriplet = Held<cholmod_triplet, cholmod_free_triplet>;
using HeldSparse = Held<cholmod_sparse, cholmod_free_sparse>;
using HeldDense = Held<cholmod_dense, cholmod_free_dense>;
using HeldFactor = Held<cholmod_factor, cholmod_free_factor>;

// The largest joint step one frame allows: the velocity limit (scaled) times the frame time.
double step_limit(const OfflineSettings& s, const Joint& j) { return s.velocity_scale * j.velocity * s.dt; }

// Per-frame dense normal-equation block H_t, g_t of the task terms at the current state.
void frame_terms(const RobotModel& m, RobotData& d, const IkTasks& tasks, const RetargetRecord& rec, int t,
                 const OfflineSettings& s, const Trajectory& tr, Eigen::MatrixXd& H, Eigen::VectorXd& g,
                 Eigen::MatrixXd& J3, Eigen::MatrixXd& J6, SupportPolygon& poly, char* floor_active, char& balance_active,
                 const std::vector<Eigen::Vector3d>& anchors) {
  H.setZero();
  g.setZero();
  forward_kinematics(m, d, tr.base[t], tr.q.col(t));
  auto add = [&](const Eigen::MatrixXd& A, const Eigen::Vector3d& e, double w) {
    H.noalias() += w * A.transpose() * A;
    g.noalias() += w * A.transpose() * e;
  };
  for (int i = 0; i < rec.positions; ++i) {
    const PositionTask& p = tasks.positions[i];
    if (!rec.position_active[size_t(t) * rec.positions + i] || p.weight <= 0) continue;
    point_jacobian(m, d, p.link, p.local, J3);
    add(J3, rec.position_target[size_t(t) * rec.positions + i] - d.link_pose[p.link].act(p.local), p.weight);
  }
  for (int i = 0; i < rec.directions; ++i) {
    const DirectionTask& dt = tasks.directions[i];
    const Eigen::Vector3d target = rec.direction_target[size_t(t) * rec.directions + i];
    if (target.squaredNorm() < 0.5 || dt.weight <= 0) continue;
    frame_jacobian(m, d, dt.link, Eigen::Vector3d::Zero(), J6);
    const Eigen::Vector3d v = d.link_pose[dt.link].R * dt.local_axis;
    Eigen::Matrix3d vx;
    vx << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    J3.noalias() = -vx * J6.bottomRows<3>();
    add(J3, target - v, dt.weight);
  }
  bool any_contact = false;
  for (int c = 0; c < rec.contacts; ++c) {
    const ContactTask& ct = tasks.contacts[c];
    const bool on = rec.in_contact[size_t(t) * rec.contacts + c];
    any_contact |= on;
    for (size_t k = 0; k < ct.sole_points.size(); ++k) {
      const Eigen::Vector3d x = d.link_pose[ct.link].act(ct.sole_points[k]);
      if (on) {
        point_jacobian(m, d, ct.link, ct.sole_points[k], J3);
        add(J3, anchors[(size_t(t) * rec.contacts + c) * rec.max_sole + k] - x, s.contact_weight);
      } else if (char& fa = floor_active[c * rec.max_sole + k]; (fa = x.z() < tasks.floor_z + (fa ? kStickyFloor : 0.0))) {
        point_jacobian(m, d, ct.link, ct.sole_points[k], J3);
        J3.topRows<2>().setZero();
        add(J3, Eigen::Vector3d(0, 0, tasks.floor_z - x.z()), s.floor_weight);
      }
    }
  }
  if (s.balance && any_contact) {
    poly.clear();
    for (int c = 0; c < rec.contacts; ++c) {
      if (!rec.in_contact[size_t(t) * rec.contacts + c]) continue;
      for (const auto& sp : tasks.contacts[c].sole_points) poly.add(d.link_pose[tasks.contacts[c].link].act(sp).head<2>());
    }
    poly.build();
    center_of_mass(m, d);
    const Eigen::Vector2d com = d.com.head<2>();
    const double margin = poly.margin(com);
    if ((balance_active = margin < s.balance_margin + (balance_active ? kStickyBalance : 0.0))) {
      // margin(com) >= balance_margin, linearised: the margin's gradient (the inward normal of
      // the nearest edge; numerical, margin is piecewise linear) through the CoM Jacobian
      constexpr double h = 1e-5;
      const Eigen::Vector2d n((poly.margin(com + Eigen::Vector2d(h, 0)) - poly.margin(com - Eigen::Vector2d(h, 0))) / (2 * h),
                              (poly.margin(com + Eigen::Vector2d(0, h)) - poly.margin(com - Eigen::Vector2d(0, h))) / (2 * h));
      com_jacobian(m, d, J3);
      J3.row(0) = n.x() * J3.row(0) + n.y() * J3.row(1);
      J3.bottomRows<2>().setZero();
      add(J3, Eigen::Vector3d(s.balance_margin - margin, 0, 0), s.balance_weight);
    }
  }
  const int b = m.base_dofs();
  for (int i = 0; i < m.nq(); ++i) {
    const double wp = s.posture_weight;
    H(b + i, b + i) += wp;
    g[b + i] += wp * (tasks.posture[i] - tr.q(i, t));
  }
  for (int i = 0; i < m.nv(); ++i) H(i, i) += s.damping;
}

// The recorded anchors of a foot in contact, made those of the foot lying flat: the sole's
// outline placed on the floor where it best fits them (2D Procrustes: yaw and translation). A
// foot anchored while tilted has its sole points projected onto the floor, a shorter outline
// no pose can reach; with contact weights of 1e6 that conflict would stall the iterations.
std::vector<Eigen::Vector3d> flat_anchors(const IkTasks& tasks, const RetargetRecord& rec, int T) {
  std::vector<Eigen::Vector3d> out = rec.anchors;
  for (int t = 0; t < T; ++t)
    for (int c = 0; c < rec.contacts; ++c) {
      if (!rec.in_contact[size_t(t) * rec.contacts + c]) continue;
      const auto& sole = tasks.contacts[c].sole_points;
      const size_t K = sole.size();
      if (K < 2) continue;
      Eigen::Vector3d* a = &out[(size_t(t) * rec.contacts + c) * rec.max_sole];
      Eigen::Vector2d pc = Eigen::Vector2d::Zero(), qc = Eigen::Vector2d::Zero();
      for (size_t k = 0; k < K; ++k) {
        pc += sole[k].head<2>() / double(K);
        qc += a[k].head<2>() / double(K);
      }
      Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
      for (size_t k = 0; k < K; ++k) H += (sole[k].head<2>() - pc) * (a[k].head<2>() - qc).transpose();
      const double th = std::atan2(H(0, 1) - H(1, 0), H(0, 0) + H(1, 1));
      const Eigen::Matrix2d R = Eigen::Rotation2Dd(th).toRotationMatrix();
      for (size_t k = 0; k < K; ++k) a[k] << qc + R * (sole[k].head<2>() - pc), tasks.floor_z;
    }
  return out;
}

}  // namespace

void add_smoothness_terms(const std::vector<DifferenceOperator>& ops, const std::vector<Eigen::VectorXd>& diff,
                          std::vector<Eigen::MatrixXd>& band, std::vector<Eigen::VectorXd>& rhs) {
  const int T = int(diff.size());
  if (!T) return;
  const long nv = diff[0].size();
  Eigen::VectorXd r(nv), acc(nv);
  for (const DifferenceOperator& op : ops) {
    const int len = int(op.c.size());
    if (op.weight <= 0 || len < 1) continue;
    if (len > int(band.size())) throw std::invalid_argument("add_smoothness_terms: band narrower than the operator");
    // r_s = sum_j c_j (x_{s+j} - x_s) (= sum_j c_j x_{s+j} as sum_j c_j = 0), from the
    // consecutive differences diff[t] = x_t - x_{t-1}; linearised r_s + sum_j c_j dx_{s+j}.
    // Cost w |r_s + sum_j c_j dx_{s+j}|^2: normal-equation entries w c_i c_j at (s+i, s+j) and
    // right-hand side -w c_j r_s.
    for (int st = 0; st + len <= T; ++st) {
      r.setZero();
      acc.setZero();
      for (int j = 1; j < len; ++j) {
        acc += diff[st + j];
        r += op.c[j] * acc;
      }
      for (int i = 0; i < len; ++i) {
        rhs[st + i] -= op.weight * op.c[i] * r;
        for (int j = i; j < len; ++j) band[j - i].col(st + i).array() += op.weight * op.c[i] * op.c[j];
      }
    }
  }
}

void offline_refine(const RobotModel& m, const IkTasks& tasks, const RetargetRecord& rec, const OfflineSettings& s,
                    Trajectory& tr) {
  const int T = tr.frames(), nv = m.nv(), nq = m.nq(), b = m.base_dofs();
  if (T < 3) return;
  const long n = long(T) * nv;
  const std::vector<DifferenceOperator> ops = smoothness_operators(s);
  // Sparsity: the dense upper block of each frame, plus per-variable couplings to t+1 .. t+kBand
  // (entries past the last frame are written as zeros on the last frame's diagonal, so the
  // pattern is the same at every iteration and the symbolic analysis is done once).
  const size_t nnz = size_t(T) * nv * (nv + 1) / 2 + size_t(kBand) * T * nv;
  Cholmod cm;
  HeldFactor L(cm);
  RobotData d(m);
  Eigen::MatrixXd H(nv, nv), J3(3, nv), J6(6, nv);
  Eigen::VectorXd g(nv);
  SupportPolygon poly;
  std::vector<Eigen::VectorXd> grad(T, Eigen::VectorXd::Zero(nv));
  // band[o].col(t): the smoothness Hessian entries between (t, v) and (t + o, v), per variable v
  std::vector<Eigen::MatrixXd> band(kBand + 1, Eigen::MatrixXd(nv, T));
  std::vector<Eigen::VectorXd> diff(T, Eigen::VectorXd::Zero(nv));
  std::vector<int> diag_at(n);
  std::vector<double> diag0(n), pin_step(n, 0.0);
  std::vector<char> pinned(n, 0);  // per variable: 0 free, else kPinLower / kPinUpper / kPinHeld
  // the floor and balance terms active at the last iteration (per frame, contact, sole point)
  const std::vector<Eigen::Vector3d> anchors = flat_anchors(tasks, rec, T);
  std::vector<char> floor_active(size_t(T) * rec.contacts * rec.max_sole, 0), balance_active(T, 0);
  for (int it = 0; it < s.iterations; ++it) {
    for (auto& B : band) B.setZero();
    for (int t = 0; t < T; ++t) {
      grad[t].setZero();  // the smoothness part first; the frame's task terms are added below
      if (t > 0) diff[t] = difference(m, tr, t, t - 1);
    }
    add_smoothness_terms(ops, diff, band, grad);
    // Velocity limits as a penalty: w_l (|dq| - l)^2 where a step exceeds l = margin * scale *
    // v_max * dt (hinge; active set re-chosen at every iteration), so the final clip rarely bites.
    if (s.velocity_limit_weight > 0)
      for (int t = 1; t < T; ++t)
        for (int i = 0; i < nq; ++i) {
          const Joint& j = m.joints[i];
          if (j.velocity <= 0) continue;
          const double lim = s.velocity_limit_margin * step_limit(s, j);
          const double dq = tr.q(i, t) - tr.q(i, t - 1);
          if (std::abs(dq) <= lim) continue;
          const double e = dq - std::copysign(lim, dq), w = s.velocity_limit_weight;
          const int v = b + i;
          band[0](v, t - 1) += w;
          band[0](v, t) += w;
          band[1](v, t - 1) -= w;
          grad[t][v] -= w * e;
          grad[t - 1][v] += w * e;
        }
    HeldTriplet Tr(cm, cholmod_allocate_triplet(n, n, nnz, 1, CHOLMOD_REAL, &cm.c));
    Tr.require("the normal equations");
    auto* ti = static_cast<int*>(Tr->i);
    auto* tj = static_cast<int*>(Tr->j);
    auto* tx = static_cast<double*>(Tr->x);
    size_t k = 0;
    auto put = [&](long r0, long c0, double v) {  // upper triangle: row <= col
      ti[k] = int(std::min(r0, c0));
      tj[k] = int(std::max(r0, c0));
      tx[k] = v;
      ++k;
    };
    for (int t = 0; t < T; ++t) {
      frame_terms(m, d, tasks, rec, t, s, tr, H, g, J3, J6, poly, &floor_active[size_t(t) * rec.contacts * rec.max_sole],
                  balance_active[t], anchors);
      grad[t] += g;
      for (int c = 0; c < nv; ++c)
        for (int r0 = 0; r0 <= c; ++r0) put(long(t) * nv + r0, long(t) * nv + c, H(r0, c) + (r0 == c ? band[0](c, t) : 0.0));
      for (int o = 1; o <= kBand; ++o)
        for (int c = 0; c < nv; ++c)
          put(long(t) * nv + c, long(std::min(t + o, T - 1)) * nv + c, t + o < T ? band[o](c, t) : 0.0);
    }
    Tr->nnz = k;
    HeldSparse A(cm, cholmod_triplet_to_sparse(Tr.get(), k, &cm.c));
    Tr.reset();
    if (!A.get()) throw std::runtime_error("offline solve: CHOLMOD could not assemble the normal equations");
    if (!L.get()) L.reset(cholmod_analyze(A.get(), &cm.c));
    if (!L.get()) throw std::runtime_error("offline solve: CHOLMOD analysis failed (status " + std::to_string(cm.c.status) + ")");
    // where each variable's diagonal entry sits in A (upper triangle, by column)
    const auto* Ap = static_cast<const int*>(A->p);
    const auto* Ai = static_cast<const int*>(A->i);
    auto* Ax = static_cast<double*>(A->x);
    for (long c = 0; c < n; ++c) {
      diag_at[c] = -1;
      for (int q = Ap[c]; q < Ap[c + 1]; ++q)
        if (Ai[q] == c) diag_at[c] = q;
      if (diag_at[c] < 0)  // cannot happen: every diagonal entry is written (maybe as 0)
        throw std::logic_error("offline solve: missing diagonal entry");
      diag0[c] = Ax[diag_at[c]];
    }
    HeldDense rhs(cm, cholmod_zeros(n, 1, CHOLMOD_REAL, &cm.c));
    rhs.require("a vector");
    auto* rx = static_cast<double*>(rhs->x);
    for (int t = 0; t < T; ++t) Eigen::Map<Eigen::VectorXd>(rx + long(t) * nv, nv) = grad[t];
    // Position limits and locked joints, an active set: a joint the step would take past a
    // bound is pinned there (a stiff diagonal term towards the bound) and the system solved
    // again, so the other joints make up for it; a pinned joint whose bound no longer holds it
    // (its multiplier, (A x - rhs) without the pin, has the wrong sign) is released. The set
    // carries over to the next iteration, so it usually settles within one factorisation.
    for (int t = 0; t < T; ++t)
      for (int i = 0; i < nq; ++i) {
        const long c = long(t) * nv + b + i;
        const Joint& j = m.joints[i];
        if (!tasks.locked.empty() && tasks.locked[i]) pinned[c] = kPinHeld;
        if (pinned[c] == kPinLower) pin_step[c] = j.lower - tr.q(i, t);
        else if (pinned[c] == kPinUpper) pin_step[c] = j.upper - tr.q(i, t);
        else if (pinned[c] == kPinHeld) pin_step[c] = 0;
      }
    HeldDense X(cm), F(cm, cholmod_zeros(n, 1, CHOLMOD_REAL, &cm.c));
    F.require("a vector");
    for (int round = 0;; ++round) {
      HeldDense R(cm, cholmod_copy_dense(rhs.get(), &cm.c));
      R.require("a vector");
      auto* Rx = static_cast<double*>(R->x);
      for (long c = 0; c < n; ++c) {
        Ax[diag_at[c]] = diag0[c];
        if (!pinned[c]) continue;
        Ax[diag_at[c]] += kPin;
        Rx[c] += kPin * pin_step[c];
      }
      cholmod_factorize(A.get(), L.get(), &cm.c);
      if (cm.c.status != CHOLMOD_OK)
        throw std::runtime_error("offline solve: CHOLMOD factorisation failed (status " + std::to_string(cm.c.status) + ")");
      X.reset(cholmod_solve(CHOLMOD_A, L.get(), R.get(), &cm.c));
      if (!X.get()) throw std::runtime_error("offline solve: CHOLMOD solve failed (status " + std::to_string(cm.c.status) + ")");
      if (round >= s.limit_rounds) break;
      const auto* xs = static_cast<const double*>(X->x);
      // multipliers: F = A0 x - rhs (A0: without the pins)
      for (long c = 0; c < n; ++c) Ax[diag_at[c]] = diag0[c];
      std::copy(rx, rx + n, static_cast<double*>(F->x));
      double alpha[2] = {1, 0}, beta[2] = {-1, 0};
      cholmod_sdmult(A.get(), 0, alpha, beta, X.get(), F.get(), &cm.c);
      const auto* fx = static_cast<const double*>(F->x);
      bool changed = false;
      for (int t = 0; t < T; ++t)
        for (int i = 0; i < nq; ++i) {
          const Joint& j = m.joints[i];
          const long c = long(t) * nv + b + i;
          if (!j.bounded || pinned[c] == kPinHeld) continue;
          if (pinned[c]) {
            if ((pinned[c] == kPinLower) == (fx[c] >= 0)) continue;
            pinned[c] = 0;  // released: the other terms pull it inside
            changed = true;
            continue;
          }
          const double q1 = tr.q(i, t) + xs[c];
          if (q1 >= j.lower && q1 <= j.upper) continue;
          pinned[c] = q1 < j.lower ? kPinLower : kPinUpper;
          pin_step[c] = (q1 < j.lower ? j.lower : j.upper) - tr.q(i, t);
          changed = true;
        }
      if (!changed) break;
    }
    const auto* xx = static_cast<const double*>(X->x);
    double max_step = 0;
    for (long i = 0; i < n; ++i) max_step = std::max(max_step, std::abs(xx[i]));
    // trust region: scale the whole step so no variable moves more than s.max_step
    const double scale = max_step > s.max_step ? s.max_step / max_step : 1.0;
    for (int t = 0; t < T; ++t) {
      IkState st{tr.base[t], tr.q.col(t)};
      const Eigen::VectorXd dx = scale * Eigen::Map<const Eigen::VectorXd>(xx + long(t) * nv, nv);
      IkSolver::integrate(m, st, dx);
      for (int i = 0; i < nq; ++i) {
        const Joint& j = m.joints[i];
        if (j.bounded) st.q[i] = std::clamp(st.q[i], j.lower, j.upper);
        if (!tasks.locked.empty() && tasks.locked[i]) st.q[i] = tr.q(i, t);
      }
      tr.base[t] = st.base;
      tr.q.col(t) = st.q;
    }
    if (max_step < 1e-7) break;
  }
  // Velocity limits as hard bounds: clip every step forwards in time.
  for (int t = 1; t < T; ++t)
    for (int i = 0; i < nq; ++i) {
      const Joint& j = m.joints[i];
      if (j.velocity <= 0) continue;
      const double step = step_limit(s, j);
      tr.q(i, t) = std::clamp(tr.q(i, t), tr.q(i, t - 1) - step, tr.q(i, t - 1) + step);
      if (j.bounded) tr.q(i, t) = std::clamp(tr.q(i, t), j.lower, j.upper);
    }
}

}  // namespace stickbot::infer

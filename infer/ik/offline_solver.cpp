#include "infer/ik/offline_solver.h"

#include <cholmod.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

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

// Per-frame dense normal-equation block H_t, g_t of the task terms at the current state.
void frame_terms(const RobotModel& m, RobotData& d, const IkTasks& tasks, const RetargetRecord& rec, int t,
                 const OfflineSettings& s, const Trajectory& tr, Eigen::MatrixXd& H, Eigen::VectorXd& g,
                 Eigen::MatrixXd& J3, Eigen::MatrixXd& J6, SupportPolygon& poly) {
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
        add(J3, rec.anchors[(size_t(t) * rec.contacts + c) * rec.max_sole + k] - x, s.contact_weight);
      } else if (x.z() < tasks.floor_z) {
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
    if (poly.margin(com) < s.balance_margin) {
      const Eigen::Vector2d target = poly.pull_inside(com, s.balance_margin);
      com_jacobian(m, d, J3);
      J3.row(2).setZero();
      add(J3, Eigen::Vector3d(target.x() - com.x(), target.y() - com.y(), 0), s.balance_weight);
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

}  // namespace

void offline_refine(const RobotModel& m, const IkTasks& tasks, const RetargetRecord& rec, const OfflineSettings& s,
                    Trajectory& tr) {
  const int T = tr.frames(), nv = m.nv(), nq = m.nq(), b = m.base_dofs();
  if (T < 3) return;
  const long n = long(T) * nv;
  // Sparsity: the dense upper block of each frame, plus diagonal couplings to t+1 and t+2.
  const size_t nnz = size_t(T) * nv * (nv + 1) / 2 + 2 * size_t(T) * nv;
  Cholmod cm;
  cholmod_factor* L = nullptr;
  RobotData d(m);
  Eigen::MatrixXd H(nv, nv), J3(3, nv), J6(6, nv);
  Eigen::VectorXd g(nv);
  SupportPolygon poly;
  std::vector<Eigen::VectorXd> grad(T, Eigen::VectorXd::Zero(nv));
  const double wv = s.velocity_weight, wa = s.acceleration_weight;
  // Coefficients of the smoothness Hessian: (t, t) diagonal, (t, t+1), (t, t+2).
  auto diag_coeff = [&](int t) {
    double c = 0;
    if (t > 0) c += wv;
    if (t < T - 1) c += wv;
    // acceleration residuals centred at k = t-1, t, t+1 with coefficients 1, -2, 1
    for (int k = t - 1; k <= t + 1; ++k) {
      if (k < 1 || k > T - 2) continue;
      const double coef = k == t ? -2.0 : 1.0;
      c += wa * coef * coef;
    }
    return c;
  };
  auto off1_coeff = [&](int t) {  // between t and t+1
    double c = -wv;
    for (int k : {t, t + 1}) {
      if (k < 1 || k > T - 2) continue;
      // residual k involves (k-1, k, k+1) with (1, -2, 1); pair (t, t+1)
      const double ct = t == k ? -2.0 : 1.0, ct1 = t + 1 == k ? -2.0 : 1.0;
      c += wa * ct * ct1;
    }
    return c;
  };
  for (int it = 0; it < s.iterations; ++it) {
    cholmod_triplet* Tr = cholmod_allocate_triplet(n, n, nnz, 1, CHOLMOD_REAL, &cm.c);
    auto* ti = static_cast<int*>(Tr->i);
    auto* tj = static_cast<int*>(Tr->j);
    auto* tx = static_cast<double*>(Tr->x);
    size_t k = 0;
    auto put = [&](long r, long c, double v) {  // upper triangle: row <= col
      ti[k] = int(std::min(r, c));
      tj[k] = int(std::max(r, c));
      tx[k] = v;
      ++k;
    };
    for (int t = 0; t < T; ++t) {
      frame_terms(m, d, tasks, rec, t, s, tr, H, g, J3, J6, poly);
      grad[t] = g;
      const double dc = diag_coeff(t);
      for (int c = 0; c < nv; ++c)
        for (int r = 0; r <= c; ++r) put(long(t) * nv + r, long(t) * nv + c, H(r, c) + (r == c ? dc : 0.0));
      for (int c = 0; c < nv; ++c) {
        put(long(t) * nv + c, long(std::min(t + 1, T - 1)) * nv + c, t + 1 < T ? off1_coeff(t) : 0.0);
        put(long(t) * nv + c, long(std::min(t + 2, T - 1)) * nv + c, t + 2 < T && t + 1 <= T - 2 ? wa : 0.0);
      }
    }
    // smoothness gradient: -(d/dx) of w |residual|^2 / 2 at dx = 0
    for (int t = 1; t < T; ++t) {
      const Eigen::VectorXd v = difference(m, tr, t, t - 1);
      grad[t] -= wv * v;
      grad[t - 1] += wv * v;
    }
    for (int t = 1; t + 1 < T; ++t) {
      const Eigen::VectorXd a = difference(m, tr, t + 1, t) - difference(m, tr, t, t - 1);
      grad[t + 1] -= wa * a;
      grad[t] += 2 * wa * a;
      grad[t - 1] -= wa * a;
    }
    Tr->nnz = k;
    cholmod_sparse* A = cholmod_triplet_to_sparse(Tr, k, &cm.c);
    cholmod_free_triplet(&Tr, &cm.c);
    if (!L) L = cholmod_analyze(A, &cm.c);
    cholmod_factorize(A, L, &cm.c);
    if (cm.c.status != CHOLMOD_OK) {
      cholmod_free_sparse(&A, &cm.c);
      cholmod_free_factor(&L, &cm.c);
      throw std::runtime_error("offline solve: CHOLMOD factorisation failed (status " + std::to_string(cm.c.status) + ")");
    }
    cholmod_dense* rhs = cholmod_zeros(n, 1, CHOLMOD_REAL, &cm.c);
    auto* rx = static_cast<double*>(rhs->x);
    for (int t = 0; t < T; ++t) Eigen::Map<Eigen::VectorXd>(rx + long(t) * nv, nv) = grad[t];
    cholmod_dense* X = cholmod_solve(CHOLMOD_A, L, rhs, &cm.c);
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
    cholmod_free_dense(&X, &cm.c);
    cholmod_free_dense(&rhs, &cm.c);
    cholmod_free_sparse(&A, &cm.c);
    if (max_step < 1e-7) break;
  }
  cholmod_free_factor(&L, &cm.c);
  (void)b;
  // Velocity limits as hard bounds: clip every step forwards in time.
  for (int t = 1; t < T; ++t)
    for (int i = 0; i < nq; ++i) {
      const Joint& j = m.joints[i];
      if (j.velocity <= 0) continue;
      const double step = s.velocity_scale * j.velocity * s.dt;
      tr.q(i, t) = std::clamp(tr.q(i, t), tr.q(i, t - 1) - step, tr.q(i, t - 1) + step);
      if (j.bounded) tr.q(i, t) = std::clamp(tr.q(i, t), j.lower, j.upper);
    }
}

}  // namespace stickbot::infer

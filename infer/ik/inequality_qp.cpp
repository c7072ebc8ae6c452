#include "infer/ik/inequality_qp.h"

#include <cassert>
#include <cmath>
#include <limits>

namespace stickbot::infer {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A constraint counts as violated below -kFeasTol (rad or m: far below anything the IK resolves,
// far above the round-off of a full step, which lands on s = 0 to ~1e-16).
constexpr double kFeasTol = 1e-10;

}  // namespace

InequalityQp::InequalityQp(int n, int max_rows)
    : n_(n),
      max_rows_(max_rows),
      J_(n, n),
      R_(n, n),
      Jp_(n, n),
      order_(Eigen::VectorXi::LinSpaced(n, 0, n - 1)),
      dvec_(n),
      z_(n),
      r_(n),
      u_(n),
      diag_inv_(n),
      active_(n),
      is_active_(2 * n + max_rows),
      empty_C_(0, n),
      empty_d_(0) {}

void InequalityQp::set_elimination_order(const Eigen::VectorXi& order) {
  assert(order.size() == n_);
  order_ = order;
}

bool InequalityQp::factorize(const Eigen::MatrixXd& H) {
  // Cholesky P H P^T = L L^T (lower triangle, left-looking) with R_ as scratch: the active-set
  // loop only uses R_ after this. Plain loops over contiguous column pieces (axpy form, which
  // the compiler vectorises): at n ~ 35 Eigen's blocked LLT and triangular solve spend more in
  // blocking and GEMM dispatch than in arithmetic. Updates by an exact zero of L are skipped
  // (they change nothing): with a good elimination order most are.
  const int n = n_;
  double* L = R_.data();
  const int* perm = order_.data();
  for (int j = 0; j < n; ++j) {
    double* lj = L + size_t(j) * n;
    const double* hj = H.data() + size_t(perm[j]) * n;
    for (int i = j; i < n; ++i) lj[i] = hj[perm[i]];
    for (int k = 0; k < j; ++k) {
      const double* lk = L + size_t(k) * n;
      const double f = lk[j];
      if (f == 0) continue;
      for (int i = j; i < n; ++i) lj[i] -= f * lk[i];
    }
    const double pivot = lj[j];
    if (!(pivot > 0) || !std::isfinite(pivot)) return false;
    const double inv = 1 / std::sqrt(pivot);
    for (int i = j; i < n; ++i) lj[i] *= inv;
    diag_inv_[j] = 1 / lj[j];  // the substitution below multiplies: a divide per entry is a latency chain
  }
  // Jp = L^-T, right-looking on Jp's columns: Jp^T = L^-1 is lower, so column i of Jp is row i
  // of L^-1 (entries 0..i, zero before the first non-zero `first`). Row k of L^-1 is final once
  // scaled; it then eliminates L(i, k) from the rows below. Every update is an axpy over
  // contiguous columns with the factor read from L: the column-by-column forward substitution
  // instead reloads each entry right after a vector store wrote it, and stalls on store
  // forwarding.
  Jp_.setIdentity();
  double* J = Jp_.data();
  for (int k = 0; k < n; ++k) {
    double* jk = J + size_t(k) * n;
    int first = 0;
    while (jk[first] == 0) ++first;  // jk[k] != 0
    for (int c = first; c <= k; ++c) jk[c] *= diag_inv_[k];
    const double* lk = L + size_t(k) * n;
    for (int i = k + 1; i < n; ++i) {
      const double f = lk[i];
      if (f == 0) continue;
      double* ji = J + size_t(i) * n;
      for (int c = first; c <= k; ++c) ji[c] -= f * jk[c];
    }
  }
  // J = P^T Jp: row a of Jp is variable perm[a]'s row.
  for (int c = 0; c < n; ++c)
    for (int a = 0; a < n; ++a) J_(perm[a], c) = Jp_(a, c);
  return true;
}

double InequalityQp::slack(int p, const Eigen::VectorXd& x) const {
  if (p < n_) return x[p] - (*lo_)[p];
  if (p < 2 * n_) return (*hi_)[p - n_] - x[p - n_];
  const int k = p - 2 * n_;
  return (*d_rows_)[k] - C_->row(k).dot(x);
}

void InequalityQp::project(int p) {
  if (p < n_) {
    dvec_ = J_.row(p).transpose();
  } else if (p < 2 * n_) {
    dvec_ = -J_.row(p - n_).transpose();
  } else {
    dvec_.noalias() = J_.transpose() * C_->row(p - 2 * n_).transpose();
    dvec_ = -dvec_;
  }
}

void InequalityQp::add_active(int p, double u) {
  // Rotate d = J^T n_p so that only its first q+1 entries are non-zero; J follows (J G^T), so
  // J^T N_active stays [R; 0] and the new column of R is the head of d.
  for (int j = n_ - 1; j > q_; --j) {
    const double a = dvec_[j - 1], b = dvec_[j];
    if (b == 0) continue;
    const double h = std::sqrt(a * a + b * b), c = a / h, s = b / h;  // no hypot: entries are far from overflow
    dvec_[j - 1] = h;
    dvec_[j] = 0;
    for (int i = 0; i < n_; ++i) {
      const double x0 = J_(i, j - 1), x1 = J_(i, j);
      J_(i, j - 1) = c * x0 + s * x1;
      J_(i, j) = -s * x0 + c * x1;
    }
  }
  R_.col(q_).head(q_ + 1) = dvec_.head(q_ + 1);
  active_[q_] = p;
  u_[q_] = u;
  is_active_[p] = 1;
  ++q_;
}

void InequalityQp::drop_active(int l) {
  is_active_[active_[l]] = 0;
  for (int j = l; j + 1 < q_; ++j) {
    active_[j] = active_[j + 1];
    u_[j] = u_[j + 1];
    R_.col(j).head(q_) = R_.col(j + 1).head(q_);
  }
  // R is now upper Hessenberg from column l on: restore it with rotations of rows (j, j+1),
  // applied to the matching columns of J.
  for (int j = l; j + 1 < q_; ++j) {
    const double a = R_(j, j), b = R_(j + 1, j);
    if (b == 0) continue;
    const double h = std::sqrt(a * a + b * b), c = a / h, s = b / h;  // no hypot: entries are far from overflow
    for (int k = j; k + 1 < q_; ++k) {
      const double x0 = R_(j, k), x1 = R_(j + 1, k);
      R_(j, k) = c * x0 + s * x1;
      R_(j + 1, k) = -s * x0 + c * x1;
    }
    R_(j + 1, j) = 0;
    for (int i = 0; i < n_; ++i) {
      const double x0 = J_(i, j), x1 = J_(i, j + 1);
      J_(i, j) = c * x0 + s * x1;
      J_(i, j + 1) = -s * x0 + c * x1;
    }
  }
  --q_;
}

double InequalityQp::row_multiplier(int k) const {
  for (int j = 0; j < q_; ++j)
    if (active_[j] == 2 * n_ + k) return u_[j];
  return 0;
}

int InequalityQp::solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lo,
                        const Eigen::VectorXd& hi, Eigen::VectorXd& x) {
  return solve(H, g, lo, hi, empty_C_, empty_d_, 0, x);
}

int InequalityQp::solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lo,
                        const Eigen::VectorXd& hi, const Eigen::MatrixXd& C, const Eigen::VectorXd& d, int m,
                        Eigen::VectorXd& x) {
  assert(H.rows() == n_ && g.size() == n_ && x.size() == n_ && m <= max_rows_);
  assert(m == 0 || (C.cols() == n_ && C.rows() >= m && d.size() >= m));
  C_ = &C, d_rows_ = &d, lo_ = &lo, hi_ = &hi;
  if (!factorize(H)) return kNotPositiveDefinite;
  r_.noalias() = J_.transpose() * g;  // the unconstrained minimiser H^-1 g = J J^T g
  x.noalias() = J_ * r_;
  q_ = 0;
  const int total = 2 * n_ + m;
  is_active_.head(total).setZero();
  const int max_steps = 10 * (n_ + m) + 50;
  int steps = 0;
  for (;;) {
    // the most violated inactive constraint
    int p = -1;
    double worst = -kFeasTol;
    for (int c = 0; c < total; ++c) {
      if (is_active_[c]) continue;
      const double s = slack(c, x);
      if (s < worst) worst = s, p = c;
    }
    if (p < 0) return steps;
    double up = 0;  // multiplier of p, grown by the steps below
    for (;;) {
      if (++steps > max_steps) return steps;  // cannot happen in exact arithmetic; x is the best so far
      project(p);
      const int nf = n_ - q_;
      z_.noalias() = J_.rightCols(nf) * dvec_.tail(nf);  // primal direction
      if (q_) {  // dual direction r = R^-1 d1
        auto r = r_.head(q_);
        r = dvec_.head(q_);
        R_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>().solveInPlace(r);
      }
      // partial step: the first active constraint whose multiplier reaches 0
      double t1 = kInf;
      int l = -1;
      for (int j = 0; j < q_; ++j)
        if (r_[j] > 1e-14 && u_[j] / r_[j] < t1) t1 = u_[j] / r_[j], l = j;
      // full step: makes p active (n_p^T z = |d2|^2)
      const double dd = dvec_.tail(nf).squaredNorm();
      const double t2 = dd > 1e-16 * dvec_.squaredNorm() ? -slack(p, x) / dd : kInf;
      const double t = std::min(t1, t2);
      if (t == kInf) return kInfeasible;
      if (q_) u_.head(q_) -= t * r_.head(q_);
      up += t;
      if (t2 == kInf) {  // p is dependent on the active set: only the multipliers move
        drop_active(l);
        continue;
      }
      x.noalias() += t * z_;
      if (t2 <= t1) {
        add_active(p, up);
        break;
      }
      drop_active(l);
    }
  }
}

}  // namespace stickbot::infer

#include "infer/ik/box_qp.h"

#include <algorithm>
#include <cmath>
#include <cassert>
#include <limits>

namespace stickbot::infer {

BoxQp::BoxQp(int n) : n_(n), M_(n, n), rhs_(n), y_(n), grad_(n), state_(n), llt_(n) {}

int BoxQp::solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lo,
                 const Eigen::VectorXd& hi, Eigen::VectorXd& x) {
  assert(H.rows() == n_ && g.size() == n_ && x.size() == n_);
  for (int i = 0; i < n_; ++i) {
    assert(lo[i] <= hi[i]);
    x[i] = std::clamp(0.0, lo[i], hi[i]);
    // Start with everything free (a free variable may sit on its bound: the ratio test pins it
    // as soon as the step would leave the box); equal bounds are pinned for good.
    state_[i] = lo[i] == hi[i] ? -1 : 0;
  }
  const int max_iter = 4 * n_ + 10;
  for (int it = 0; it < max_iter; ++it) {
    // Minimiser over the free variables with the pinned ones held: M y = rhs.
    M_ = H;
    rhs_ = g;
    for (int i = 0; i < n_; ++i) {
      if (!state_[i]) continue;
      rhs_.noalias() -= H.col(i) * x[i];
    }
    for (int i = 0; i < n_; ++i) {
      if (!state_[i]) continue;
      M_.row(i).setZero();
      M_.col(i).setZero();
      M_(i, i) = 1;
      rhs_[i] = x[i];
    }
    llt_.compute(M_);
    if (llt_.info() != Eigen::Success) return -1;
    y_ = rhs_;
    llt_.solveInPlace(y_);
    // Step from x towards y until the first free variable hits a bound.
    double t = 1;
    int blocking = -1;
    for (int i = 0; i < n_; ++i) {
      if (state_[i]) continue;
      const double d = y_[i] - x[i];
      if (d < 0 && y_[i] < lo[i]) {
        const double ti = (lo[i] - x[i]) / d;
        if (ti < t) t = ti, blocking = i;
      } else if (d > 0 && y_[i] > hi[i]) {
        const double ti = (hi[i] - x[i]) / d;
        if (ti < t) t = ti, blocking = i;
      }
    }
    if (blocking >= 0) {
      t = std::max(t, 0.0);
      for (int i = 0; i < n_; ++i)
        if (!state_[i]) x[i] += t * (y_[i] - x[i]);
      const bool at_lo = y_[blocking] < lo[blocking];
      x[blocking] = at_lo ? lo[blocking] : hi[blocking];
      state_[blocking] = at_lo ? -1 : 1;
      continue;
    }
    x = y_;
    // KKT: pinned variables must be held by their bound (gradient pushes outwards).
    grad_.noalias() = H * x;  // (H * x - g in one expression would allocate a temporary)
    grad_ -= g;
    // The gradient is only as exact as the Cholesky solve: judge it relative to the problem's
    // scale (contact weights make H span ~10 orders of magnitude), or pinning and releasing
    // would cycle on round-off until the iteration limit.
    double scale = 1;
    for (int i = 0; i < n_; ++i) scale = std::max({scale, std::abs(g[i]), std::abs(H(i, i) * x[i])});
    int release = -1;
    double worst = 1e-9 * scale;
    for (int i = 0; i < n_; ++i) {
      if (!state_[i] || lo[i] == hi[i]) continue;
      const double push = state_[i] < 0 ? -grad_[i] : grad_[i];  // > 0: wants to move inside
      if (push > worst) worst = push, release = i;
    }
    if (release < 0) return it + 1;
    state_[release] = 0;
  }
  return max_iter;
}

}  // namespace stickbot::infer

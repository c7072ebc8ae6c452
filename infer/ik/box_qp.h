// infer/ik/box_qp.h — small dense convex QP with box constraints, solved exactly by a primal
// active-set method:
//
//   minimise 0.5 x^T H x - g^T x   subject to  lo <= x <= hi      (H symmetric positive definite)
//
// Why this and not a general QP solver: every inequality of the per-frame IK (joint position
// limits, velocity limits as |dq| <= v_max*dt) is a bound on one variable, so the active set is
// a set of variables pinned at a bound. Each step solves the free block with one Cholesky of an
// n x n matrix in which pinned variables are replaced by identity rows; n is ~35 for a G1.
// Converges in a finite number of steps (at most a few for warm-started IK).
// Workspace sized at construction; solve() does not allocate. Requires lo <= 0 <= hi is NOT
// needed: the start point is clamp(0, lo, hi). lo <= hi must hold (asserted).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace stickbot::infer {

class BoxQp {
 public:
  explicit BoxQp(int n);
  // Returns the number of active-set iterations, or -1 if H was not positive definite.
  int solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
            Eigen::VectorXd& x);

 private:
  int n_;
  Eigen::MatrixXd M_;
  Eigen::VectorXd rhs_, y_, grad_;
  Eigen::Matrix<signed char, Eigen::Dynamic, 1> state_;  // 0 free, -1 at lo, +1 at hi
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

}  // namespace stickbot::infer

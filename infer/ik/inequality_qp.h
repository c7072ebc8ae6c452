// infer/ik/inequality_qp.h — small dense strictly convex QP with box bounds and a few general
// linear inequalities, solved exactly by the dual active-set method of Goldfarb and Idnani
// (Math. Programming 27, 1983; the algorithm behind quadprog):
//
//   minimise 0.5 x^T H x - g^T x   subject to  lo <= x <= hi,  C.row(k) x <= d[k]  (k < m)
//
// Why this and not the primal box QP (infer/ik/box_qp.h): balance puts the floor projection of
// the CoM inside the support polygon, one general inequality per polygon edge in the joint
// step (the CoM Jacobian's rows), and at the start of a step the CoM may already be outside —
// a primal method needs a feasible start, the dual method starts at the unconstrained minimum
// and adds violated constraints one by one, so no phase 1 is needed and infeasibility is
// detected, not looped on. Each constraint added or dropped costs O(n^2) (Givens rotations on
// J = L^-T and the triangular R), not a fresh O(n^3) factorisation per active-set change as in
// BoxQp; one Cholesky of H per solve. n is ~35 for a G1, m <= a dozen polygon edges.
//
// Workspace sized at construction (n, max_rows); solve() does not allocate. lo <= hi must hold.
// Returns the number of active-set changes (>= 0), kNotPositiveDefinite if H is not positive
// definite, or kInfeasible if the constraints admit no point (x then holds the last iterate,
// which satisfies only some constraints: the caller must relax and solve again).
#pragma once

#include <Eigen/Core>

namespace stickbot::infer {

class InequalityQp {
 public:
  static constexpr int kNotPositiveDefinite = -1;
  static constexpr int kInfeasible = -2;

  InequalityQp(int n, int max_rows);
  int solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
            const Eigen::MatrixXd& C, const Eigen::VectorXd& d, int m, Eigen::VectorXd& x);
  // Box-only convenience (m = 0).
  int solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
            Eigen::VectorXd& x);

  // Elimination order of the Cholesky factorisation (a permutation of 0..n-1; default identity).
  // Any order gives the same solution up to round-off; a good one skips work on H's zeros. For
  // IK normal equations, H(i, j) != 0 only where joints i and j share a root path: ordering
  // every joint before its ancestors (floating base last) makes L as sparse as H (no fill-in,
  // Featherstone's LTL argument) and most of the factorisation's updates vanish.
  void set_elimination_order(const Eigen::VectorXi& order);

  // Multipliers of the active general rows after a successful solve (for tests): lambda[k] >= 0,
  // 0 for inactive rows.
  double row_multiplier(int k) const;

 private:
  // Constraint p: p < n lower bound of x_p, p < 2n upper bound of x_(p-n), else general row p-2n;
  // all in the form s_p(x) = n_p^T x - b_p >= 0.
  double slack(int p, const Eigen::VectorXd& x) const;
  // J_ = P^T L^-T for P H P^T = L L^T (so J_ J_^T = H^-1); false if H is not positive definite
  bool factorize(const Eigen::MatrixXd& H);
  void project(int p);  // d_ = J^T n_p
  void add_active(int p, double u);
  void drop_active(int l);

  int n_, max_rows_, q_ = 0;
  const Eigen::MatrixXd* C_ = nullptr;
  const Eigen::VectorXd *d_rows_ = nullptr, *lo_ = nullptr, *hi_ = nullptr;
  Eigen::MatrixXd J_, R_, Jp_;  // Jp_: L^-T in elimination order, scratch of factorize()
  Eigen::VectorXi order_;
  Eigen::VectorXd dvec_, z_, r_, u_, diag_inv_;
  Eigen::VectorXi active_;
  Eigen::Matrix<signed char, Eigen::Dynamic, 1> is_active_;
  Eigen::MatrixXd empty_C_;
  Eigen::VectorXd empty_d_;
};

}  // namespace stickbot::infer

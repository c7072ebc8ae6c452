// Box QP exactness, IK self-consistency (targets made by robot FK), hard limits, velocity
// bounds, balance, and no allocation per frame.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <random>

#include "infer/ik/box_qp.h"
#include "infer/ik/ik_solver.h"
#include "infer/ik/inequality_qp.h"
#include "infer/ik/support_polygon.h"
#include "infer/kinematics/center_of_mass.h"
#include "infer/kinematics/forward_kinematics.h"
#include "infer/robot/urdf_loader.h"
#include "tests/common/alloc_counter.h"
#include "tests/common/paths.h"
#include "tests/infer/test_robots.h"

using namespace stickbot::infer;

namespace {

// Projected gradient descent to high precision: slow but obviously right.
Eigen::VectorXd reference_box_qp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lo,
                                 const Eigen::VectorXd& hi) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(g.size()).cwiseMax(lo).cwiseMin(hi);
  const double L = H.operatorNorm();
  for (int it = 0; it < 200000; ++it) x = (x - (H * x - g) / L).cwiseMax(lo).cwiseMin(hi);
  return x;
}

Eigen::VectorXd random_q(const RobotModel& m, std::mt19937& rng, double shrink = 0.8) {
  Eigen::VectorXd q(m.nq());
  for (int i = 0; i < m.nq(); ++i) {
    const Joint& j = m.joints[i];
    const double mid = j.bounded ? 0.5 * (j.lower + j.upper) : 0, half = j.bounded ? 0.5 * (j.upper - j.lower) : 2;
    std::uniform_real_distribution<double> u(mid - shrink * half, mid + shrink * half);
    q[i] = u(rng);
  }
  return q;
}

// Position tasks on the given links (origins) with targets from FK of (base, q).
IkTasks tasks_from_fk(const RobotModel& m, const std::vector<int>& links, const Pose& base, const Eigen::VectorXd& q) {
  RobotData d(m);
  forward_kinematics(m, d, base, q);
  IkTasks t;
  for (int l : links) {
    PositionTask p;
    p.name = m.links[l].name;
    p.link = l;
    p.local = Eigen::Vector3d(0.1, 0.05, -0.05);
    p.target = d.link_pose[l].act(p.local);
    t.positions.push_back(p);
  }
  t.posture = Eigen::VectorXd::Zero(m.nq());
  t.posture_weight = Eigen::VectorXd::Zero(m.nq());
  return t;
}

double max_task_error(const RobotModel& m, const IkTasks& t, const IkState& s) {
  RobotData d(m);
  forward_kinematics(m, d, s.base, s.q);
  double e = 0;
  for (const auto& p : t.positions) e = std::max(e, (d.link_pose[p.link].act(p.local) - p.target).norm());
  return e;
}

void expect_within_limits(const RobotModel& m, const Eigen::VectorXd& q) {
  for (int i = 0; i < m.nq(); ++i)
    if (m.joints[i].bounded) {
      EXPECT_GE(q[i], m.joints[i].lower) << m.joints[i].name;
      EXPECT_LE(q[i], m.joints[i].upper) << m.joints[i].name;
    }
}

std::vector<int> g1_task_links(const RobotModel& m) {
  std::vector<int> l;
  for (const char* n : {"pelvis", "torso_link", "left_shoulder_roll_link", "right_shoulder_roll_link", "left_elbow_link",
                        "right_elbow_link", "left_wrist_yaw_link", "right_wrist_yaw_link", "left_hip_roll_link",
                        "right_hip_roll_link", "left_knee_link", "right_knee_link", "left_ankle_roll_link",
                        "right_ankle_roll_link", "head_link"})
    l.push_back(m.require_link(n));
  return l;
}

}  // namespace

TEST(BoxQp, MatchesProjectedGradientOnRandomProblems) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0, 1);
  for (int trial = 0; trial < 20; ++trial) {
    const int dim = 3 + trial % 8;
    Eigen::MatrixXd A(dim + 2, dim);
    for (int i = 0; i < A.size(); ++i) A.data()[i] = n(rng);
    const Eigen::MatrixXd H = A.transpose() * A + 0.1 * Eigen::MatrixXd::Identity(dim, dim);
    Eigen::VectorXd g(dim), lo(dim), hi(dim), x(dim);
    for (int i = 0; i < dim; ++i) {
      g[i] = 3 * n(rng);
      lo[i] = -std::abs(n(rng)) * 0.5;
      hi[i] = std::abs(n(rng)) * 0.5;
    }
    if (trial % 3 == 0) lo[0] = hi[0] = 0.2;  // a pinned variable
    if (trial % 4 == 0) lo[1] = 0.1;          // 0 outside the box
    BoxQp qp(dim);
    ASSERT_GT(qp.solve(H, g, lo, hi, x), 0);
    const Eigen::VectorXd want = reference_box_qp(H, g, lo, hi);
    EXPECT_LT((x - want).cwiseAbs().maxCoeff(), 1e-6) << "trial " << trial;
    EXPECT_TRUE(((x - lo).array() >= -1e-15).all() && ((hi - x).array() >= -1e-15).all());
  }
}

TEST(InequalityQp, BoxOnlyMatchesProjectedGradient) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0, 1);
  for (int trial = 0; trial < 20; ++trial) {
    const int dim = 3 + trial % 8;
    Eigen::MatrixXd A(dim + 2, dim);
    for (int i = 0; i < A.size(); ++i) A.data()[i] = n(rng);
    const Eigen::MatrixXd H = A.transpose() * A + 0.1 * Eigen::MatrixXd::Identity(dim, dim);
    Eigen::VectorXd g(dim), lo(dim), hi(dim), x(dim);
    for (int i = 0; i < dim; ++i) g[i] = 3 * n(rng), lo[i] = -std::abs(n(rng)) * 0.5, hi[i] = std::abs(n(rng)) * 0.5;
    if (trial % 3 == 0) lo[0] = hi[0] = 0.2;
    InequalityQp qp(dim, 4);
    ASSERT_GE(qp.solve(H, g, lo, hi, x), 0);
    EXPECT_LT((x - reference_box_qp(H, g, lo, hi)).cwiseAbs().maxCoeff(), 1e-6) << "trial " << trial;
  }
}

// General rows: the answer must satisfy the KKT conditions (feasible; multipliers >= 0 and zero
// on slack rows; the gradient balanced by the row multipliers, and by box multipliers of the
// right sign at the bounds), which characterise the unique optimum of a strictly convex QP.
TEST(InequalityQp, GeneralRowsSatisfyKkt) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0, 1);
  int solved = 0, infeasible = 0, binding = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int dim = 3 + trial % 33, m = 1 + trial % 8;
    Eigen::MatrixXd A(dim + 2, dim), C(8, dim);
    for (int i = 0; i < A.size(); ++i) A.data()[i] = n(rng);
    for (int i = 0; i < C.size(); ++i) C.data()[i] = n(rng);
    Eigen::MatrixXd H = A.transpose() * A + 0.1 * Eigen::MatrixXd::Identity(dim, dim);
    if (trial % 5 == 0) H.topLeftCorner(2, 2) += 1e6 * Eigen::MatrixXd::Identity(2, 2);  // contact-like weights
    Eigen::VectorXd g(dim), lo(dim), hi(dim), x(dim), d(8);
    for (int i = 0; i < dim; ++i) g[i] = 3 * n(rng), lo[i] = -std::abs(n(rng)) * 0.5, hi[i] = std::abs(n(rng)) * 0.5;
    for (int k = 0; k < 8; ++k) d[k] = 0.3 * n(rng);  // often violated at x = 0
    InequalityQp qp(dim, 8);
    const int r = qp.solve(H, g, lo, hi, C, d, m, x);
    if (r == InequalityQp::kInfeasible) {
      ++infeasible;
      continue;
    }
    ASSERT_GE(r, 0);
    ++solved;
    Eigen::VectorXd grad = H * x - g;
    for (int k = 0; k < m; ++k) {
      const double lam = qp.row_multiplier(k), s = d[k] - C.row(k).dot(x);
      EXPECT_GE(s, -1e-8) << "trial " << trial << " row " << k;
      EXPECT_GE(lam, 0.0);
      if (lam > 1e-9) {
        EXPECT_LT(std::abs(s), 1e-8);
        ++binding;
      }
      grad += lam * C.row(k).transpose();
    }
    for (int i = 0; i < dim; ++i) {
      ASSERT_GE(x[i], lo[i] - 1e-12);
      ASSERT_LE(x[i], hi[i] + 1e-12);
      const bool at_lo = x[i] - lo[i] < 1e-9, at_hi = hi[i] - x[i] < 1e-9;
      const double tol = 1e-6 * (1 + std::abs(g[i]) + H.row(i).cwiseAbs().maxCoeff() * 1e-6);
      if (at_lo && at_hi) continue;
      if (at_lo) EXPECT_GE(grad[i], -tol) << "trial " << trial;
      else if (at_hi) EXPECT_LE(grad[i], tol) << "trial " << trial;
      else EXPECT_NEAR(grad[i], 0.0, tol) << "trial " << trial << " var " << i;
    }
  }
  EXPECT_GT(solved, 200);
  EXPECT_GT(binding, 100);  // the rows mattered
  EXPECT_GT(infeasible, 0);
}

// The solver's own Cholesky and L^-T at the IK's size and scale (a G1: n = 35, contact weights
// 1e6 beside damping 1e-4): with loose bounds the answer is H^-1 g; an indefinite H is refused.
TEST(InequalityQp, FactorisationAtIkScaleAndIndefiniteH) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0, 1);
  const int dim = 35;
  Eigen::MatrixXd A(40, dim);
  for (int i = 0; i < A.size(); ++i) A.data()[i] = n(rng);
  A.topRows(8) *= 1e3;  // contact rows, weight 1e6
  Eigen::MatrixXd H = A.transpose() * A + 1e-4 * Eigen::MatrixXd::Identity(dim, dim);
  Eigen::VectorXd g(dim), x(dim);
  for (int i = 0; i < dim; ++i) g[i] = n(rng);
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(dim, -1e9), hi = -lo;
  InequalityQp qp(dim, 4);
  ASSERT_EQ(qp.solve(H, g, lo, hi, x), 0);
  const Eigen::VectorXd ref = H.ldlt().solve(g);
  EXPECT_LT((x - ref).norm(), 1e-6 * ref.norm());
  // another elimination order, tight bounds and general rows: the same optimum
  Eigen::VectorXd lo2 = Eigen::VectorXd::Constant(dim, -0.05), hi2 = -lo2, x1(dim), x2(dim);
  Eigen::MatrixXd C(3, dim);
  for (int i = 0; i < C.size(); ++i) C.data()[i] = n(rng);
  const Eigen::VectorXd d = Eigen::VectorXd::Constant(3, 0.01);
  ASSERT_GT(qp.solve(H, g, lo2, hi2, C, d, 3, x1), 0);
  Eigen::VectorXi order(dim);
  for (int i = 0; i < dim; ++i) order[i] = i;
  std::shuffle(order.data(), order.data() + dim, rng);
  qp.set_elimination_order(order);
  ASSERT_GT(qp.solve(H, g, lo2, hi2, C, d, 3, x2), 0);
  EXPECT_LT((x2 - x1).cwiseAbs().maxCoeff(), 1e-9);
  H(dim - 1, dim - 1) = -1;
  EXPECT_EQ(qp.solve(H, g, lo, hi, x), InequalityQp::kNotPositiveDefinite);
}

TEST(InequalityQp, DetectsInfeasibleRows) {
  const Eigen::MatrixXd H = Eigen::MatrixXd::Identity(2, 2);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(2), lo = Eigen::VectorXd::Constant(2, -1), hi = -lo, x(2), d(2);
  Eigen::MatrixXd C(2, 2);
  C << 1, 1, -1, 0;  // x0 + x1 <= -3 cannot hold in the box
  d << -3, 5;
  InequalityQp qp(2, 2);
  EXPECT_EQ(qp.solve(H, g, lo, hi, C, d, 2, x), InequalityQp::kInfeasible);
  d[0] = -1.5;  // now it can: x0 = x1 = -0.75
  ASSERT_GE(qp.solve(H, g, lo, hi, C, d, 2, x), 0);
  EXPECT_NEAR(x[0], -0.75, 1e-12);
  EXPECT_NEAR(x[1], -0.75, 1e-12);
  EXPECT_NEAR(qp.row_multiplier(0), 0.75, 1e-12);
}

TEST(SupportPolygon, HullMarginAndPull) {
  SupportPolygon p;
  for (auto v : {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 1), Eigen::Vector2d(0, 1),
                 Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(0.2, 0.9)})
    p.add(v);
  p.build();
  EXPECT_EQ(p.size(), 4);
  EXPECT_NEAR(p.margin({0.5, 0.5}), 0.5, 1e-12);
  EXPECT_NEAR(p.margin({0.1, 0.5}), 0.1, 1e-12);
  EXPECT_NEAR(p.margin({1.5, 0.5}), -0.5, 1e-12);
  EXPECT_NEAR(p.margin({2, 2}), -std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(p.inscribed_radius(), 0.5, 1e-12);
  const Eigen::Vector2d in = p.pull_inside({3, 0.5}, 0.1);
  EXPECT_NEAR(p.margin(in), 0.1, 1e-9);
}

TEST(IkSolver, ToyReachesFkTargetsAndRespectsLimits) {
  const RobotModel m = load_urdf_string(stickbot::test::kToyUrdf, "toy.urdf");
  std::mt19937 rng(1);
  IkSettings s;
  s.max_iterations = 100;
  s.enforce_velocity = false;
  s.damping = 1e-9;  // exactness of the Gauss-Newton core (retargeting damps more)
  s.step_tolerance = 1e-12;
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = random_q(m, rng);
    IkTasks t = tasks_from_fk(m, {4, 5, 7}, Pose{}, q);
    IkSolver ik(m, s);
    // a start 0.3 rad from the answer (far starts may end in another local minimum: IK is
    // non-convex; retargeting always warm-starts from the previous frame)
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    IkState st{Pose{}, q};
    for (int i = 0; i < m.nq(); ++i) st.q[i] += u(rng);
    ik.solve(t, st);
    EXPECT_LT(max_task_error(m, t, st), 1e-6) << "trial " << trial << " q " << q.transpose() << " got " << st.q.transpose();
    expect_within_limits(m, st.q);
  }
}

TEST(IkSolver, UnreachableTargetStopsAtHardLimit) {
  const RobotModel m = load_urdf_string(stickbot::test::kToyUrdf, "toy.urdf");
  IkSettings s;
  s.max_iterations = 50;
  s.enforce_velocity = false;
  IkSolver ik(m, s);
  // the slide joint (prismatic, -0.1..0.2) pushed far beyond its upper limit
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nq());
  q[2] = 1.0;
  IkTasks t = tasks_from_fk(m, {m.require_link("d")}, Pose{}, q);
  IkState st{Pose{}, Eigen::VectorXd::Zero(m.nq())};
  ik.solve(t, st);
  EXPECT_NEAR(st.q[2], 0.2, 1e-5);
  expect_within_limits(m, st.q);
}

TEST(IkSolver, G1WholeBodyTracksFkTrajectoryWithinVelocityLimits) {
  STICKBOT_REQUIRE_SHARED(shared);
  const RobotModel m = load_urdf_file(shared + "/robots/unitree_g1/g1_29dof_rev_1_0.urdf", {true});
  const std::vector<int> links = g1_task_links(m);
  std::mt19937 rng(2);
  const Eigen::VectorXd qa = random_q(m, rng, 0.4), qb = random_q(m, rng, 0.4);
  IkSettings s;
  s.dt = 1.0 / 30;
  IkSolver ik(m, s);
  IkState st{Pose{}, qa};
  st.base.p = Eigen::Vector3d(0, 0, 0.75);
  Eigen::VectorXd prev = st.q;
  double worst = 0;
  const int frames = 60;
  IkTasks t = tasks_from_fk(m, links, st.base, qa);
  for (int f = 0; f < frames; ++f) {
    const double a = 0.5 - 0.5 * std::cos(M_PI * f / (frames - 1));
    const Eigen::VectorXd q = (1 - a) * qa + a * qb;
    Pose base;
    base.p = Eigen::Vector3d(0.2 * a, 0, 0.75 - 0.05 * a);
    const IkTasks truth = tasks_from_fk(m, links, base, q);
    for (size_t k = 0; k < t.positions.size(); ++k) t.positions[k].target = truth.positions[k].target;
    ik.solve(t, st);
    worst = std::max(worst, max_task_error(m, t, st));
    expect_within_limits(m, st.q);
    if (f > 0) {
      for (int i = 0; i < m.nq(); ++i)
        ASSERT_LE(std::abs(st.q[i] - prev[i]), m.joints[i].velocity * s.dt + 1e-9) << m.joints[i].name;
    }
    prev = st.q;
  }
  EXPECT_LT(worst, 5e-3);  // warm-started, 4 GN steps per frame, exact targets
}

TEST(IkSolver, VelocityBoundClipsAJump) {
  const RobotModel m = load_urdf_string(stickbot::test::kToyUrdf, "toy.urdf");
  IkSettings s;
  s.dt = 0.01;
  s.max_iterations = 20;
  IkSolver ik(m, s);
  IkState st{Pose{}, Eigen::VectorXd::Zero(m.nq())};
  IkTasks t = tasks_from_fk(m, {5}, Pose{}, st.q);
  ik.solve(t, st);  // first frame: no velocity reference
  Eigen::VectorXd q = st.q;
  q[0] = 1.5;       // j1 wants +1.5 rad in one 10 ms frame; limit 3 rad/s * 0.95
  t = tasks_from_fk(m, {5}, Pose{}, q);
  const Eigen::VectorXd before = st.q;
  ik.solve(t, st);
  EXPECT_NEAR(std::abs(st.q[0] - before[0]), 0.95 * 3 * 0.01, 1e-6);
}

// The floating base's speed bound: a base target jump is followed at base_speed per world axis
// (and base_turn_rate about each), as joints follow at their velocity limits; unbounded it jumps.
TEST(IkSolver, BaseSpeedBoundClipsABaseJump) {
  const RobotModel m = load_urdf_string(stickbot::test::kToyUrdf, "toy.urdf", {true});
  ASSERT_TRUE(m.floating_base);
  std::vector<int> links;
  for (int l = 1; l < int(m.links.size()); ++l) links.push_back(l);
  Pose far;
  far.p = Eigen::Vector3d(0.5, -0.3, 0.1);
  far.R = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  auto jump = [&](double speed, double turn, Pose& moved) {
    IkSettings s;
    s.dt = 0.01;
    s.max_iterations = 20;
    s.max_step = 1.0;
    s.base_speed = speed;
    s.base_turn_rate = turn;
    IkSolver ik(m, s);
    IkState st{Pose{}, Eigen::VectorXd::Zero(m.nq())};
    IkTasks t = tasks_from_fk(m, links, Pose{}, st.q);
    ik.solve(t, st);  // first frame: no speed reference
    const Pose before = st.base;
    t = tasks_from_fk(m, links, far, st.q);
    ik.solve(t, st);
    moved.p = st.base.p - before.p;
    moved.R = st.base.R * before.R.transpose();
  };
  Pose bounded, free;
  jump(1.0, 2.0, bounded);
  jump(0.0, 0.0, free);
  for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(bounded.p[k]), 1.0 * 0.01 + 1e-9) << k;
  EXPECT_NEAR(bounded.p.x(), 0.01, 1e-6);   // the bound binds on the axes the target is far along
  EXPECT_NEAR(bounded.p.y(), -0.01, 1e-6);
  const Eigen::AngleAxisd turned(bounded.R);
  const Eigen::Vector3d w = turned.angle() * turned.axis();
  for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(w[k]), 2.0 * 0.01 + 1e-6) << k;
  EXPECT_NEAR(std::abs(w.z()), 0.02, 1e-4);  // binding (its sign is the best trade with the capped shift)
  EXPECT_GT(free.p.x(), 0.4);  // unbounded, the base jumps most of the way in one frame
  EXPECT_GT(Eigen::AngleAxisd(free.R).angle(), 0.4);
}

TEST(IkSolver, BalanceKeepsComOverTheFeet) {
  STICKBOT_REQUIRE_SHARED(shared);
  const RobotModel m = load_urdf_file(shared + "/robots/unitree_g1/g1_29dof_rev_1_0.urdf", {true});
  IkSettings s;
  s.balance = true;
  s.enforce_velocity = false;
  s.max_iterations = 30;
  IkSolver ik(m, s);
  IkState st{Pose{}, Eigen::VectorXd::Zero(m.nq())};
  st.base.p.z() = 0.793;  // feet on the floor at the zero pose (sole 0.035 below the ankle roll link)
  IkTasks t = tasks_from_fk(m, {m.require_link("torso_link")}, st.base, st.q);
  for (const char* foot : {"left_ankle_roll_link", "right_ankle_roll_link"}) {
    ContactTask c;
    c.name = foot;
    c.link = m.require_link(foot);
    c.sole_points = {{-0.05, 0.025, -0.035}, {-0.05, -0.025, -0.035}, {0.12, 0.03, -0.035}, {0.12, -0.03, -0.035}};
    c.anchors.resize(4);
    c.in_contact = true;
    t.contacts.push_back(c);
  }
  t.floor_z = 0;
  ik.solve(t, st);  // first frame: the feet touch down and are anchored where they stand
  {
    RobotData d0(m);
    forward_kinematics(m, d0, st.base, st.q);
    for (const ContactTask& c : t.contacts)
      for (size_t k = 0; k < c.sole_points.size(); ++k)
        ASSERT_LT((d0.link_pose[c.link].act(c.sole_points[k]) - c.anchors[k]).norm(), 1e-3) << "first frame: feet not on the floor";
  }
  // ask the torso to lean 15 cm forward: without balance the CoM leaves the feet
  t.positions[0].target += Eigen::Vector3d(0.15, 0, -0.05);
  IkState free_state = st;
  {
    IkSettings s2 = s;
    s2.balance = false;
    IkSolver free_ik(m, s2);
    IkTasks t2 = t;
    IkState start = free_state;
    t2.positions[0].target -= Eigen::Vector3d(0.15, 0, -0.05);
    free_ik.solve(t2, start);  // anchor, as above
    t2.positions[0].target += Eigen::Vector3d(0.15, 0, -0.05);
    free_state = start;
    free_ik.solve(t2, free_state);
    RobotData d(m);
    forward_kinematics(m, d, free_state.base, free_state.q);
    center_of_mass(m, d);
    SupportPolygon p;
    free_ik.build_support(t2, p);
    EXPECT_LT(p.margin(d.com.head<2>()), 0) << "the test needs a target that unbalances the robot";
  }
  const IkReport r = ik.solve(t, st);
  EXPECT_TRUE(r.balance_active);
  EXPECT_GE(r.com_margin, 0.0);
  RobotData d(m);
  forward_kinematics(m, d, st.base, st.q);
  // One frame under a 15 cm lean leaves a few mm of second-order foot error (the Gauss-Newton
  // steps are linear in the joints; no merit test undoes them); the next frame repairs it.
  for (const ContactTask& c : t.contacts)
    for (size_t k = 0; k < c.sole_points.size(); ++k)
      EXPECT_LT((d.link_pose[c.link].act(c.sole_points[k]) - c.anchors[k]).norm(), 1e-2) << "foot slid";
  const IkReport r2 = ik.solve(t, st);
  EXPECT_GE(r2.com_margin, 0.0);
  forward_kinematics(m, d, st.base, st.q);
  for (const ContactTask& c : t.contacts)
    for (size_t k = 0; k < c.sole_points.size(); ++k)
      EXPECT_LT((d.link_pose[c.link].act(c.sole_points[k]) - c.anchors[k]).norm(), 2e-3) << "foot slid (second frame)";
}

TEST(IkSolver, SolveDoesNotAllocate) {
  const RobotModel m = load_urdf_string(stickbot::test::kToyUrdf, "toy.urdf", {true});
  IkSettings s;
  s.balance = true;
  IkSolver ik(m, s);
  IkState st{Pose{}, Eigen::VectorXd::Zero(m.nq())};
  IkTasks t = tasks_from_fk(m, {4, 5, 7}, st.base, st.q);
  ContactTask c;
  c.link = m.require_link("tip");
  c.sole_points = {{0.05, 0.05, 0}, {-0.05, 0.05, 0}, {0.05, -0.05, 0}};
  c.anchors.resize(3);
  c.in_contact = true;
  t.contacts.push_back(c);
  t.directions.push_back({"dir", 5, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ(), 1.0, true});
  ik.solve(t, st);
  if (!stickbot::test::AllocCounter::available()) GTEST_SKIP() << "allocation counting unavailable (sanitizer)";
  stickbot::test::AllocCounter counter;
  for (int f = 0; f < 20; ++f) {
    t.positions[0].target.x() += 0.001;
    ik.solve(t, st);
  }
  EXPECT_EQ(counter.count(), 0u);
}

// FK, Jacobians and CoM: against an independent homogeneous-matrix chain walk from the URDF
// numbers (tests/infer/urdf_reference.h), against finite differences, and for allocation.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "infer/kinematics/center_of_mass.h"
#include "infer/kinematics/forward_kinematics.h"
#include "infer/kinematics/jacobian.h"
#include "infer/robot/urdf_loader.h"
#include "tests/common/alloc_counter.h"
#include "tests/common/paths.h"
#include "tests/infer/test_robots.h"
#include "tests/infer/urdf_reference.h"

using namespace stickbot::infer;
using stickbot::test::UrdfReference;

namespace {

Eigen::VectorXd random_q(const RobotModel& m, std::mt19937& rng) {
  Eigen::VectorXd q(m.nq());
  for (int i = 0; i < m.nq(); ++i) {
    const Joint& j = m.joints[i];
    std::uniform_real_distribution<double> u(j.bounded ? j.lower : -3.0, j.bounded ? j.upper : 3.0);
    q[i] = u(rng);
  }
  return q;
}

Pose random_base(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  Pose b;
  b.R = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
  b.p = Eigen::Vector3d(n(rng), n(rng), n(rng));
  return b;
}

Eigen::Matrix4d to_matrix(const Pose& p) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 3>(0, 0) = p.R;
  m.block<3, 1>(0, 3) = p.p;
  return m;
}

// Applies a velocity-space step to (base, q): the same convention as the Jacobians.
void step(const RobotModel& m, Pose& base, Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  const int b = m.base_dofs();
  if (b) {
    base.p += v.head<3>();
    const Eigen::Vector3d w = v.segment<3>(3);
    if (w.norm() > 0) base.R = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * base.R;
  }
  q += v.tail(m.nq());
}

Eigen::Vector3d rotation_log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

// FK of every link vs the reference walk, for random configurations and bases.
void expect_fk_matches_reference(const std::string& xml, const std::string& source, int trials, double tol) {
  UrdfReference ref(xml);
  RobotModel m = load_urdf_string(xml, source, {true});
  ASSERT_EQ(m.joints.size(), ref.movable_in_order.size());
  for (int i = 0; i < m.nq(); ++i) EXPECT_EQ(m.joints[i].name, ref.movable_in_order[i]) << "order at " << i;
  ASSERT_EQ(m.links.size(), ref.links.size());
  RobotData d(m);
  std::mt19937 rng(7);
  for (int t = 0; t < trials; ++t) {
    const Eigen::VectorXd q = random_q(m, rng);
    const Pose base = t == 0 ? Pose{} : random_base(rng);
    forward_kinematics(m, d, base, q);
    std::map<std::string, double> qn;
    for (int i = 0; i < m.nq(); ++i) qn[m.joints[i].name] = q[i];
    for (size_t l = 0; l < m.links.size(); ++l) {
      const Eigen::Matrix4d want = ref.pose(m.links[l].name, qn, to_matrix(base));
      const Eigen::Matrix4d got = to_matrix(d.link_pose[l]);
      ASSERT_LT((want - got).cwiseAbs().maxCoeff(), tol) << source << " link " << m.links[l].name << " trial " << t;
    }
  }
}

// Every point/frame Jacobian column and the CoM Jacobian against central differences.
void expect_jacobians_match_fd(const RobotModel& m, const std::vector<int>& links, int trials) {
  RobotData d(m), dp(m), dm(m);
  std::mt19937 rng(11);
  const double h = 1e-6;
  Eigen::MatrixXd J(6, m.nv()), Jc(3, m.nv());
  const Eigen::Vector3d off(0.03, -0.02, 0.05);
  for (int t = 0; t < trials; ++t) {
    const Eigen::VectorXd q = random_q(m, rng);
    const Pose base = random_base(rng);
    forward_kinematics(m, d, base, q);
    center_of_mass(m, d);
    com_jacobian(m, d, Jc);
    for (int k = 0; k < m.nv(); ++k) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(m.nv());
      e[k] = h;
      Pose bp = base, bm = base;
      Eigen::VectorXd qp = q, qm = q;
      step(m, bp, qp, e);
      step(m, bm, qm, -e);
      forward_kinematics(m, dp, bp, qp);
      forward_kinematics(m, dm, bm, qm);
      center_of_mass(m, dp);
      center_of_mass(m, dm);
      const Eigen::Vector3d dcom = (dp.com - dm.com) / (2 * h);
      ASSERT_LT((dcom - Jc.col(k)).norm(), 1e-6) << m.name << " com column " << k;
      for (int l : links) {
        frame_jacobian(m, d, l, off, J);
        const Eigen::Vector3d dx = (dp.link_pose[l].act(off) - dm.link_pose[l].act(off)) / (2 * h);
        const Eigen::Vector3d dw = rotation_log(dp.link_pose[l].R * dm.link_pose[l].R.transpose()) / (2 * h);
        ASSERT_LT((dx - J.col(k).head<3>()).norm(), 1e-6) << m.name << " link " << m.links[l].name << " col " << k;
        ASSERT_LT((dw - J.col(k).tail<3>()).norm(), 1e-6) << m.name << " link " << m.links[l].name << " col " << k;
      }
    }
  }
}

}  // namespace

TEST(RobotModel, LoadsToyRobotWithEveryJointKind) {
  RobotModel m = load_urdf_string(stickbot::test::kToyUrdf, "toy.urdf");
  ASSERT_EQ(m.nq(), 4);  // j1, j2, slide, spin (mim is a mimic)
  EXPECT_EQ(m.joints[0].name, "j1");
  EXPECT_EQ(m.joints[2].type, JointType::Prismatic);
  EXPECT_EQ(m.joints[3].type, JointType::Continuous);
  EXPECT_FALSE(m.joints[3].bounded);
  EXPECT_DOUBLE_EQ(m.joints[1].velocity, 4);
  ASSERT_EQ(m.mimics.size(), 1u);
  EXPECT_EQ(m.mimics[0].master, "j1");
  EXPECT_DOUBLE_EQ(m.mimics[0].multiplier, -0.5);
  EXPECT_NEAR(m.total_mass(), 4.4, 1e-12);
  EXPECT_EQ(m.nv(), 4);
  EXPECT_EQ(load_urdf_string(stickbot::test::kToyUrdf, "toy.urdf", {true}).nv(), 10);
}

TEST(RobotModel, BadUrdfGivesClearErrors) {
  auto message = [](const std::string& xml) {
    try {
      load_urdf_string(xml, "bad.urdf");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(R"(<robot name="r"><link name="a"/></robot>)").find("no movable joints"), std::string::npos);
  const std::string malformed = message("<robot name=\"r\">\n<link name=\"a\">\n</robot>");
  EXPECT_NE(malformed.find("bad.urdf: malformed XML at line"), std::string::npos) << malformed;
  EXPECT_NE(message("<nothing/>").find("no <robot>"), std::string::npos);
  EXPECT_NE(message(R"(<robot name="r"><link name="a"/><link name="b"/>
    <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="ghost"/></joint></robot>)")
                .find("mimics 'ghost'"),
            std::string::npos);
  EXPECT_THROW(load_urdf_file("/nonexistent/robot.urdf"), std::invalid_argument);
}

TEST(ForwardKinematics, ToyMatchesIndependentChainWalk) {
  expect_fk_matches_reference(stickbot::test::kToyUrdf, "toy.urdf", 20, 1e-12);
}

TEST(ForwardKinematics, RealRobotsMatchIndependentChainWalk) {
  STICKBOT_REQUIRE_SHARED(shared);
  for (const auto& r : stickbot::test::real_robots()) {
    SCOPED_TRACE(r.name);
    expect_fk_matches_reference(stickbot::test::read_text(shared + "/" + r.path), r.path, 5, 1e-9);
  }
}

TEST(ForwardKinematics, RealRobotFacts) {
  STICKBOT_REQUIRE_SHARED(shared);
  const RobotModel g1 = load_urdf_file(shared + "/robots/unitree_g1/g1_29dof_rev_1_0.urdf");
  ASSERT_EQ(g1.nq(), 29);
  EXPECT_EQ(g1.joints[0].name, "left_hip_pitch_joint");
  EXPECT_EQ(g1.joints[12].name, "waist_yaw_joint");
  EXPECT_EQ(g1.joints[28].name, "right_wrist_yaw_joint");
  EXPECT_NEAR(g1.total_mass(), 33.341, 1e-3);
  EXPECT_DOUBLE_EQ(g1.joints[g1.require_joint("left_knee_joint")].upper, 2.8798);
  const RobotModel nao = load_urdf_file(shared + "/robots/nao/nao_V50.urdf");
  // 26 limited revolute joints minus the RHipYawPitch mimic = 25 independent ones.
  EXPECT_EQ(nao.nq(), 25);
  EXPECT_EQ(nao.joint_index("RHipYawPitch"), -1);
  EXPECT_NEAR(nao.total_mass(), 5.305, 1e-3);
  bool found = false;
  for (const auto& mj : nao.mimics) found |= mj.name == "RHipYawPitch" && mj.master == "LHipYawPitch";
  EXPECT_TRUE(found);
  const RobotModel h1 = load_urdf_file(shared + "/robots/unitree_h1/h1.urdf");
  EXPECT_EQ(h1.nq(), 19);
  EXPECT_NEAR(h1.total_mass(), 59.338, 1e-3);
  const RobotModel pepper = load_urdf_file(shared + "/robots/pepper/pepper_1.0.urdf");
  EXPECT_EQ(pepper.nq(), 17 + 3);  // 17 limited revolute + 3 wheels; 24 finger mimics
  EXPECT_NEAR(pepper.total_mass(), 28.681, 1e-3);
}

TEST(Jacobian, ToyMatchesFiniteDifferences) {
  for (bool floating : {false, true}) {
    RobotModel m = load_urdf_string(stickbot::test::kToyUrdf, "toy.urdf", {floating});
    std::vector<int> links;
    for (size_t l = 0; l < m.links.size(); ++l) links.push_back(int(l));
    expect_jacobians_match_fd(m, links, 5);
  }
}

TEST(Jacobian, RealRobotsMatchFiniteDifferences) {
  STICKBOT_REQUIRE_SHARED(shared);
  for (const auto& r : stickbot::test::real_robots()) {
    SCOPED_TRACE(r.name);
    RobotModel m = load_urdf_file(shared + "/" + r.path, {true});
    std::vector<int> links;
    for (const auto& n : r.probe_links) links.push_back(m.require_link(n));
    expect_jacobians_match_fd(m, links, 2);
  }
}

TEST(CenterOfMass, MatchesDirectSumAndIsAllocationFree) {
  RobotModel m = load_urdf_string(stickbot::test::kToyUrdf, "toy.urdf", {true});
  RobotData d(m);
  std::mt19937 rng(3);
  const Eigen::VectorXd q = random_q(m, rng);
  const Pose base = random_base(rng);
  Eigen::MatrixXd J(6, m.nv()), Jc(3, m.nv());
  forward_kinematics(m, d, base, q);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (size_t l = 0; l < m.links.size(); ++l) sum += m.links[l].mass * d.link_pose[l].act(m.links[l].com);
  center_of_mass(m, d);
  EXPECT_LT((d.com - sum / m.total_mass()).norm(), 1e-12);
  if (!stickbot::test::AllocCounter::available()) GTEST_SKIP() << "allocation counting unavailable (sanitizer)";
  stickbot::test::AllocCounter counter;
  for (int i = 0; i < 10; ++i) {
    forward_kinematics(m, d, base, q);
    center_of_mass(m, d);
    com_jacobian(m, d, Jc);
    frame_jacobian(m, d, 5, Eigen::Vector3d(0.1, 0, 0), J);
    point_jacobian(m, d, 4, Eigen::Vector3d::Zero(), J.topRows(3));
  }
  EXPECT_EQ(counter.count(), 0u);
}

namespace {

// The compact Jacobian, scattered to its velocity indices, must be the dense one: every
// non-zero column covered exactly once (a mimic's column folded into its master's).
void expect_compact_matches_dense(const RobotModel& m, int trials) {
  RobotData d(m);
  CompactJacobian cj(m);
  Eigen::MatrixXd J(6, m.nv()), S(6, m.nv());
  std::mt19937 rng(11);
  const Eigen::Vector3d off(0.04, 0.01, -0.03);
  for (int t = 0; t < trials; ++t) {
    forward_kinematics(m, d, random_base(rng), random_q(m, rng));
    for (int l = 0; l < int(m.links.size()); ++l) {
      for (bool angular : {false, true}) {
        frame_jacobian(m, d, l, off, J);
        if (!angular) J.bottomRows<3>().setZero();
        compact_jacobian(m, d, l, off, angular, cj);
        S.setZero();
        std::vector<int> seen(m.nv(), 0);
        for (int j = 0; j < cj.cols; ++j) {
          ASSERT_GE(cj.index[j], 0);
          ASSERT_LT(cj.index[j], m.nv());
          ASSERT_EQ(seen[cj.index[j]]++, 0) << m.name << " link " << m.links[l].name << " column listed twice";
          S.col(cj.index[j]).head<3>() = cj.J.col(j).head<3>();
          if (angular) S.col(cj.index[j]).tail<3>() = cj.J.col(j).tail<3>();
        }
        ASSERT_LT((S - J).cwiseAbs().maxCoeff(), 1e-12) << m.name << " link " << m.links[l].name << " angular " << angular;
      }
    }
  }
}

}  // namespace

TEST(Jacobian, CompactMatchesDenseWithMimicsAndIsAllocationFree) {
  for (bool floating : {false, true}) {
    SCOPED_TRACE(floating);
    expect_compact_matches_dense(load_urdf_string(stickbot::test::kToyUrdf, "toy.urdf", {floating}), 5);
  }
  RobotModel m = load_urdf_string(stickbot::test::kToyUrdf, "toy.urdf", {true});
  RobotData d(m);
  CompactJacobian cj(m);
  std::mt19937 rng(5);
  forward_kinematics(m, d, random_base(rng), random_q(m, rng));
  if (!stickbot::test::AllocCounter::available()) GTEST_SKIP() << "allocation counting unavailable (sanitizer)";
  stickbot::test::AllocCounter counter;
  for (int l = 0; l < int(m.links.size()); ++l) compact_jacobian(m, d, l, Eigen::Vector3d(0.1, 0, 0), true, cj);
  EXPECT_EQ(counter.count(), 0u);
}

TEST(Jacobian, CompactMatchesDenseOnRealRobots) {
  STICKBOT_REQUIRE_SHARED(shared);
  for (const auto& r : stickbot::test::real_robots()) {
    SCOPED_TRACE(r.name);
    expect_compact_matches_dense(load_urdf_file(shared + "/" + r.path, {true}), 1);
  }
}

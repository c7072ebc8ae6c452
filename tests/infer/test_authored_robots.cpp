// The robot descriptions authored in models/robots against the real URDFs in ../shared: same
// independent joints in the same order with the same limits, link positions within 1 mm at
// random configurations (authored origins are rounded to 0.1 mm), total mass within 1%.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <tuple>

#include "infer/kinematics/forward_kinematics.h"
#include "infer/robot/robot_library.h"
#include "infer/robot/urdf_loader.h"
#include "tests/common/paths.h"

using namespace stickbot::infer;

namespace {

struct Pair {
  std::string authored, real;
  double mass_tolerance;
};

void compare(const RobotModel& a, const RobotModel& r, double mass_tol) {
  ASSERT_EQ(a.nq(), r.nq());
  for (int i = 0; i < a.nq(); ++i) {
    EXPECT_EQ(a.joints[i].name, r.joints[i].name);
    EXPECT_NEAR(a.joints[i].lower, r.joints[i].lower, 1e-9) << a.joints[i].name;
    EXPECT_NEAR(a.joints[i].upper, r.joints[i].upper, 1e-9) << a.joints[i].name;
    EXPECT_NEAR(a.joints[i].velocity, r.joints[i].velocity, 1e-9) << a.joints[i].name;
  }
  EXPECT_NEAR(a.total_mass(), r.total_mass(), mass_tol * r.total_mass());
  RobotData da(a), dr(r);
  std::mt19937 rng(9);
  int compared = 0;
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd q(a.nq());
    for (int i = 0; i < a.nq(); ++i) {
      std::uniform_real_distribution<double> u(a.joints[i].lower, a.joints[i].upper);
      q[i] = u(rng);
    }
    forward_kinematics(a, da, Pose{}, q);
    forward_kinematics(r, dr, Pose{}, q);
    for (size_t l = 0; l < a.links.size(); ++l) {
      const int k = r.link_index(a.links[l].name);
      ASSERT_GE(k, 0) << "authored link " << a.links[l].name << " is not in the real URDF";
      EXPECT_LT((da.link_pose[l].p - dr.link_pose[k].p).norm(), 1e-3) << a.links[l].name;
      EXPECT_LT((da.link_pose[l].R - dr.link_pose[k].R).cwiseAbs().maxCoeff(), 2e-3) << a.links[l].name;
      ++compared;
    }
  }
  EXPECT_GT(compared, 0);
}

}  // namespace

TEST(AuthoredRobots, LoadWithoutShared) {
  for (const char* name : {"g1", "g1_23dof", "h1", "nao", "pepper"}) {
    SCOPED_TRACE(name);
    const RobotModel m = load_robot(name, true);
    EXPECT_GT(m.nq(), 18);
    EXPECT_GT(m.total_mass(), 4.0);
  }
  EXPECT_THROW(resolve_robot("no_such_robot"), std::invalid_argument);
}

TEST(AuthoredRobots, MatchTheRealUrdfs) {
  STICKBOT_REQUIRE_SHARED(shared);
  const std::vector<Pair> pairs = {{"g1", "robots/unitree_g1/g1_29dof_rev_1_0.urdf", 0.01},
                                   {"g1_23dof", "robots/unitree_g1/g1_23dof_rev_1_0.urdf", 0.01},
                                   {"h1", "robots/unitree_h1/h1.urdf", 0.01},
                                   // fingers (0.1 kg) are not authored: the grippers are one joint each
                                   {"nao", "robots/nao/nao_V50_rhand_fix.urdf", 0.03},
                                   // fingers are not authored (their mass is ~1% of Pepper's)
                                   {"pepper", "robots/pepper/pepper_1.0.urdf", 0.02}};
  for (const Pair& p : pairs) {
    SCOPED_TRACE(p.authored);
    compare(load_robot(p.authored, false), load_urdf_file(shared + "/" + p.real), p.mass_tolerance);
  }
}

// Pepper's arm against the MDH table of the Pepper thesis (Table 4.1, mm): shoulder at
// d = -57, r = +-149.76, b = 86.82 from the torso frame; upper arm r = 181.2 with a 15 mm elbow
// offset (d); forearm r = 150 (joint 10's d = 23.6 is the offset of the tilted wrist frame).
TEST(AuthoredRobots, PepperArmMatchesTheMdhTable) {
  const RobotModel m = load_robot("pepper", false);
  RobotData d(m);
  forward_kinematics(m, d, Pose{}, Eigen::VectorXd::Zero(m.nq()));
  auto p = [&](const char* l) { return d.link_pose[m.require_link(l)].p; };
  const Eigen::Vector3d torso = p("torso");
  for (const auto& [sh, el, wr, side] : {std::tuple{"LShoulder", "LElbow", "l_wrist", 1.0}, std::tuple{"RShoulder", "RElbow", "r_wrist", -1.0}}) {
    const Eigen::Vector3d s = p(sh) - torso;
    EXPECT_NEAR(s.x(), -0.057, 1e-3);
    EXPECT_NEAR(s.y(), side * 0.14976, 1e-3);
    EXPECT_NEAR(s.z(), 0.08682, 1e-3);
    EXPECT_NEAR((p(el) - p(sh)).norm(), std::hypot(0.1812, 0.015), 1e-3);
    EXPECT_NEAR((p(wr) - p(el)).norm(), 0.150, 1e-3);
  }
  EXPECT_EQ(m.joint_index("LWristYaw") - m.joint_index("LShoulderPitch"), 4);  // 5 arm DoF
}

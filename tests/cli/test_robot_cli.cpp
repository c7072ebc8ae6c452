// End to end: `stickbot robot info|fk` as users run them; FK checked against an independent
// chain walk of the same URDF; bad input -> exit code 2 with the file named.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "tests/common/cli_run.h"
#include "tests/common/paths.h"
#include "tests/common/temp_dir.h"
#include "tests/infer/urdf_reference.h"

namespace fs = std::filesystem;

namespace {

using stickbot::test::CliRun;
using stickbot::test::read_file;
using stickbot::test::run_stickbot;
using stickbot::test::scratch_dir;

std::string models() { return stickbot::test::fixture("../../models"); }

// Writes a random configuration CSV over `joints` and checks `robot fk` against the reference.
void expect_fk_matches_reference(const std::string& robot_arg, const std::string& urdf_path,
                                 const std::vector<std::string>& joints, const std::vector<std::string>& links) {
  const std::string csv = scratch_dir() + "/q.csv";
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  std::vector<std::map<std::string, double>> rows(6);
  {
    std::ofstream f(csv);
    f.precision(17);
    for (size_t i = 0; i < joints.size(); ++i) f << (i ? "," : "") << joints[i];
    f << "\n";
    for (auto& r : rows) {
      for (size_t i = 0; i < joints.size(); ++i) {
        r[joints[i]] = u(rng);
        f << (i ? "," : "") << r[joints[i]];
      }
      f << "\n";
    }
  }
  std::string list;
  for (const auto& l : links) list += (list.empty() ? "" : ",") + l;
  const CliRun r = run_stickbot("robot fk " + robot_arg + " --q " + csv + " --links " + list);
  ASSERT_EQ(r.code, 0) << r.err;
  const stickbot::test::UrdfReference ref(stickbot::test::read_text(urdf_path));
  std::istringstream in(r.out);
  int row, lines = 0;
  std::string link;
  double x, y, z;
  while (in >> row >> link >> x >> y >> z) {
    const Eigen::Matrix4d T = ref.pose(link, rows.at(row));
    EXPECT_LT((T.block<3, 1>(0, 3) - Eigen::Vector3d(x, y, z)).norm(), 1e-8) << link << " row " << row;
    ++lines;
  }
  EXPECT_EQ(lines, int(rows.size() * links.size()));
}

}  // namespace

TEST(RobotCli, InfoJsonListsJointsLimitsMassAndLimbs) {
  const CliRun r = run_stickbot("robot info g1 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["dof"], 29);
  EXPECT_EQ(j["joints"][3]["name"], "left_knee_joint");
  EXPECT_DOUBLE_EQ(j["joints"][3]["upper"].get<double>(), 2.8798);
  EXPECT_DOUBLE_EQ(j["joints"][3]["velocity"].get<double>(), 20);
  EXPECT_NEAR(j["total_mass_kg"].get<double>(), 33.34, 0.05);
  EXPECT_EQ(j["limbs"]["left_arm"]["end"], "left_wrist_yaw_link");
  EXPECT_EQ(j["limbs"]["right_leg"]["middle"], "right_knee_link");
  const CliRun nao = run_stickbot("robot info nao --json");
  ASSERT_EQ(nao.code, 0) << nao.err;
  const auto n = nlohmann::json::parse(nao.out);
  ASSERT_EQ(n["mimic_joints"].size(), 1u);
  EXPECT_EQ(n["mimic_joints"][0]["name"], "RHipYawPitch");
}

TEST(RobotCli, FkMatchesIndependentChainWalkOnAuthoredG1) {
  expect_fk_matches_reference("g1", models() + "/robots/g1_29dof.urdf",
                              {"left_hip_pitch_joint", "left_knee_joint", "waist_yaw_joint", "left_shoulder_pitch_joint",
                               "left_elbow_joint", "left_wrist_yaw_joint", "right_ankle_roll_joint"},
                              {"left_wrist_yaw_link", "right_ankle_roll_link", "torso_link"});
}

TEST(RobotCli, FkMatchesIndependentChainWalkOnRealRobots) {
  STICKBOT_REQUIRE_SHARED(shared);
  expect_fk_matches_reference(shared + "/robots/nao/nao_V50.urdf", shared + "/robots/nao/nao_V50.urdf",
                              {"LHipYawPitch", "LKneePitch", "RShoulderPitch", "RElbowYaw", "RElbowRoll", "HeadYaw"},
                              {"r_wrist", "l_sole", "r_sole", "Head"});
  expect_fk_matches_reference(shared + "/robots/pepper/pepper_1.0.urdf", shared + "/robots/pepper/pepper_1.0.urdf",
                              {"HipPitch", "KneePitch", "LShoulderPitch", "LElbowYaw", "LWristYaw"}, {"l_wrist", "Head"});
}

TEST(RobotCli, BadInputExitsTwoWithTheFileNamed) {
  const std::string d = scratch_dir();
  { std::ofstream(d + "/nojoints.urdf") << R"(<robot name="r"><link name="a"/></robot>)"; }
  CliRun r = run_stickbot("robot info " + d + "/nojoints.urdf");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("nojoints.urdf: URDF has no movable joints"), std::string::npos) << r.err;
  r = run_stickbot("robot info no_such_robot");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("not a known robot"), std::string::npos) << r.err;
  { std::ofstream(d + "/bad.csv") << "left_knee_joint,waist_yaw_joint\n0.1,abc\n"; }
  r = run_stickbot("robot fk g1 --q " + d + "/bad.csv --links torso_link");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.csv:2: column 'waist_yaw_joint'"), std::string::npos) << r.err;
  r = run_stickbot("robot fk g1 --q " + d + "/bad.csv --links no_link");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no link named 'no_link'"), std::string::npos) << r.err;
}

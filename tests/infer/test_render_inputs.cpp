// infer/render inputs: trajectory files read back what stickbot retarget writes (every format,
// any joint order), human keypoints arrive z-up with sides and edges, inputs are classified by
// content, and bad files fail naming what is wrong.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>

#include "data/keypoint_set.h"
#include "infer/render/human_frames.h"
#include "infer/render/render_inputs.h"
#include "infer/render/trajectory_reader.h"
#include "infer/retarget/trajectory_io.h"
#include "infer/robot/robot_library.h"
#include "infer/robot/urdf_loader.h"
#include "tests/common/paths.h"
#include "tests/common/temp_dir.h"

using namespace stickbot;
using namespace stickbot::infer;
using namespace stickbot::infer::render;

namespace {

const char* const kTwoJoints = R"(<robot name="two">
  <link name="base"/><link name="a"/><link name="b"/>
  <joint name="ja" type="revolute"><parent link="base"/><child link="a"/>
    <axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="jb" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.5"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
</robot>)";

Trajectory sample(int frames) {
  Trajectory tr;
  tr.fps = 50;
  tr.joint_names = {"ja", "jb"};
  tr.q.resize(2, frames);
  for (int t = 0; t < frames; ++t) {
    Pose p;
    p.R = Eigen::AngleAxisd(0.1 * t, Eigen::Vector3d(0.3, 0.4, 1).normalized()).toRotationMatrix();
    p.p = Eigen::Vector3d(0.01 * t, -0.02 * t, 0.7);
    tr.base.push_back(p);
    tr.q.col(t) << 0.05 * t, -0.03 * t;
  }
  return tr;
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

}  // namespace

TEST(RenderTrajectory, ReadsBackEveryFormat) {
  test::TempDir dir;
  const RobotModel m = load_urdf_string(kTwoJoints, "two.urdf");
  const Trajectory tr = sample(6);
  for (const auto& [name, fmt] : {std::pair{"t.csv", TrajectoryFormat::Csv}, {"u.csv", TrajectoryFormat::UnitreeCsv},
                                  {"t.json", TrajectoryFormat::Json}, {"t.h5", TrajectoryFormat::H5}}) {
    write_trajectory(dir.file(name), tr, fmt);
    const Trajectory back = read_trajectory(dir.file(name), m, 50);
    ASSERT_EQ(back.frames(), 6) << name;
    EXPECT_NEAR(back.fps, 50, 1e-6) << name;
    EXPECT_LT((back.q - tr.q).cwiseAbs().maxCoeff(), 1e-8) << name;
    for (int t = 0; t < 6; ++t) {
      EXPECT_LT((back.base[t].p - tr.base[t].p).norm(), 1e-8) << name;
      EXPECT_LT((back.base[t].R - tr.base[t].R).norm(), 1e-7) << name;
    }
  }
  EXPECT_EQ(classify_input(dir.file("t.h5")), InputKind::Trajectory);
  EXPECT_EQ(classify_input(dir.file("t.json")), InputKind::Trajectory);
  EXPECT_EQ(classify_input(dir.file("u.csv")), InputKind::Trajectory);
}

TEST(RenderTrajectory, CsvColumnsInAnyOrderMapToTheModel) {
  test::TempDir dir;
  const RobotModel m = load_urdf_string(kTwoJoints, "two.urdf");
  write(dir.file("swap.csv"), "time,x,y,z,qx,qy,qz,qw,jb,ja\n0,0,0,0,0,0,0,1,0.2,0.1\n0.1,0,0,0,0,0,0,1,0.4,0.3\n");
  const Trajectory tr = read_trajectory(dir.file("swap.csv"), m);
  EXPECT_NEAR(tr.fps, 10, 1e-9);
  EXPECT_DOUBLE_EQ(tr.q(0, 1), 0.3);  // ja
  EXPECT_DOUBLE_EQ(tr.q(1, 1), 0.4);  // jb
}

TEST(RenderTrajectory, WrongRobotOrBrokenFilesFailNamingTheProblem) {
  test::TempDir dir;
  const RobotModel m = load_urdf_string(kTwoJoints, "two.urdf");
  auto message = [&](const std::string& file) {
    try {
      read_trajectory(file, m);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  write(dir.file("other.csv"), "time,x,y,z,qx,qy,qz,qw,ja,knee\n0,0,0,0,0,0,0,1,0,0\n");
  EXPECT_NE(message(dir.file("other.csv")).find("joint 'knee' is not a joint of two"), std::string::npos);
  write(dir.file("missing.csv"), "time,x,y,z,qx,qy,qz,qw,ja\n0,0,0,0,0,0,0,1,0\n");
  EXPECT_NE(message(dir.file("missing.csv")).find("no column for joint 'jb'"), std::string::npos);
  write(dir.file("short.csv"), "0,0,0,0,0,0,1,0.1\n");  // unitree-csv needs 7 + 2 numbers
  EXPECT_NE(message(dir.file("short.csv")).find("short.csv:1: expected 9 numbers, got 8"), std::string::npos);
  write(dir.file("text.csv"), "0,0,0,0,0,0,1,0.1,abc\n");
  EXPECT_NE(message(dir.file("text.csv")).find("'abc' is not a number"), std::string::npos);
  write(dir.file("empty.csv"), "");
  EXPECT_NE(message(dir.file("empty.csv")).find("no frames"), std::string::npos);
  write(dir.file("zero.csv"), "0,0,0,0,0,0,0,0.1,0.2\n");
  EXPECT_NE(message(dir.file("zero.csv")).find("quaternion is zero"), std::string::npos);
  write(dir.file("bad.json"), "{\"fps\": 30}");
  EXPECT_NE(message(dir.file("bad.json")).find("missing 'joint_names'"), std::string::npos);
  write(dir.file("bad.h5"), "not hdf5");
  EXPECT_NE(message(dir.file("bad.h5")).find("bad.h5"), std::string::npos);
  EXPECT_NE(message(dir.file("nothing.csv")).find("no such file"), std::string::npos);
  EXPECT_NE(message(dir.file("x.txt")).find("no such file"), std::string::npos);
}

TEST(RenderHuman, KeypointSetFramesAreZUpWithSidesAndEdges) {
  const data::KeypointSet set = data::load_keypoint_set("stick24");
  std::vector<float> kp(size_t(2) * set.size() * 3, 0.f);
  kp[0] = 1, kp[1] = 2, kp[2] = 3;  // keypoint 0 at frame 0, y-up source
  const HumanFrames h = human_frames_from_keypoint_set(set, kp.data(), 2, 30, "y");
  EXPECT_EQ(h.at(0, 0), Eigen::Vector3d(3, 1, 2));  // (x, y, z) -> (z, x, y)
  EXPECT_EQ(h.edges.size(), set.edges.size());
  EXPECT_EQ(h.side[set.find("ElbowLeft")], 1);
  EXPECT_EQ(h.side[set.find("ElbowRight")], -1);
  EXPECT_EQ(h.side[set.find("SpineMid")], 0);
  EXPECT_NO_THROW(h.validate());
  EXPECT_THROW(human_frames_from_keypoint_set(set, kp.data(), 2, 30, "w"), std::invalid_argument);
}

TEST(RenderHuman, AlignmentTurnsTheFigureToFacePlusX) {
  // Hips along x (left at +x): facing = lateral x up = -y. After alignment: facing +x, left +y.
  HumanMotion m;
  m.fps = 30;
  m.frames = 1;
  m.names = {"pelvis", "l_hip", "r_hip", "l_ankle", "r_ankle", "neck"};
  m.positions = {{5, 5, 1}, {5.1, 5, 1}, {4.9, 5, 1}, {5.1, 5, 0.1}, {4.9, 5, 0.1}, {5, 5, 1.5}};
  const HumanFrames h = human_frames_from_motion(m);
  EXPECT_EQ(h.edges.size(), 5u);  // hips, ankles... each joined to its nearest present parent
  const HumanFrames a = aligned_to_robot_world(h);
  EXPECT_NEAR(a.at(0, 1).y(), 0.1, 1e-12);   // l_hip on +y
  EXPECT_NEAR(a.at(0, 1).x(), 0, 1e-12);
  EXPECT_NEAR(a.at(0, 0).x(), 0, 1e-12);     // pelvis above the origin
  EXPECT_NEAR(a.at(0, 0).y(), 0, 1e-12);
  EXPECT_NEAR(a.at(0, 3).z(), 0, 1e-12);     // ankles on the floor
}

TEST(RenderHuman, KeypointJsonIsAHumanClip) {
  test::TempDir dir;
  write(dir.file("clip.json"),
        R"({"fps": 30, "names": ["pelvis", "l_hip", "r_hip"], "positions": [[[0,0,1],[0,0.1,1],[0,-0.1,1]]]})");
  EXPECT_EQ(classify_input(dir.file("clip.json")), InputKind::Human);
  const HumanFrames h = load_human_frames(dir.file("clip.json"), {});
  EXPECT_EQ(h.frames, 1);
  EXPECT_EQ(h.label, "clip");
  write(dir.file("clip.xyz"), "");
  EXPECT_THROW(classify_input(dir.file("clip.xyz")), std::invalid_argument);
}

TEST(RenderHuman, Hdm05ClipThroughTheAcclaimMap) {
  STICKBOT_REQUIRE_SHARED(shared);
  const std::string amc = shared + "/data/hdm05/amc/HDM_bd_depositFloorR_001_120.amc";
  if (!std::filesystem::exists(amc)) GTEST_SKIP() << amc << " is absent";
  const HumanFrames h = load_human_frames(amc, {});
  EXPECT_NEAR(h.fps, 120, 1e-9);
  EXPECT_GT(h.frames, 100);
  EXPECT_EQ(h.num_keypoints(), 24);
  const HumanFrames a = aligned_to_robot_world(h);
  double top = 0;
  for (int k = 0; k < a.num_keypoints(); ++k) top = std::max(top, a.at(0, k).z());
  EXPECT_GT(top, 1.4) << "a standing adult, z up";
  EXPECT_LT(top, 2.1);
}

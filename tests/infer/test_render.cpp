// infer/render: the pictures. Videos reopen with the right frame count and size, sheets decode
// to the expected size, the drawn skeleton is where the camera projects it, joint colours
// follow limit proximity, and bad input fails before anything is written.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "data/keypoint_set.h"
#include "infer/kinematics/forward_kinematics.h"
#include "infer/render/limit_proximity.h"
#include "infer/render/render.h"
#include "infer/robot/robot_library.h"
#include "infer/robot/urdf_loader.h"
#include "tests/common/temp_dir.h"

namespace fs = std::filesystem;
using namespace stickbot;
using namespace stickbot::infer;
using namespace stickbot::infer::render;

namespace {

// A 1 m arm standing on the floor: base -> (j1, pitch, +-1 rad) upper -> (j2, pitch, +-1 rad)
// lower -> (fixed) tip.
const char* const kArm = R"(<robot name="arm">
  <link name="base"/><link name="upper"/><link name="lower"/><link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="upper"/><child link="lower"/>
    <origin xyz="0 0 0.4"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="tipj" type="fixed"><parent link="lower"/><child link="tip"/><origin xyz="0 0 0.3"/></joint>
</robot>)";

RobotModel arm() { return load_urdf_string(kArm, "arm.urdf"); }

Trajectory arm_trajectory(int frames, double j1, double j2) {
  Trajectory tr;
  tr.fps = 30;
  tr.joint_names = {"j1", "j2"};
  tr.base.assign(frames, Pose());
  tr.q.resize(2, frames);
  for (int t = 0; t < frames; ++t) tr.q.col(t) << j1 * t / std::max(1, frames - 1), j2;
  return tr;
}

// A 1.7 m figure standing with its arms out, facing +y in a y-up source: the renderer must
// turn it to face +x.
HumanFrames standing_human(int frames) {
  const data::KeypointSet set = data::load_keypoint_set("h36m17");
  std::vector<float> kp(size_t(frames) * set.size() * 3, 0.f);
  auto put = [&](int t, const char* name, double x, double y, double z) {
    const int k = set.find(name);
    ASSERT_GE(k, 0) << name;
    float* p = &kp[(size_t(t) * set.size() + k) * 3];
    p[0] = float(x), p[1] = float(y), p[2] = float(z);
  };
  for (int t = 0; t < frames; ++t) {
    // y-up, facing +z, the subject's left on +x (the Acclaim convention).
    put(t, "Hip", 0, 0.95, 0);
    put(t, "LHip", 0.1, 0.95, 0), put(t, "RHip", -0.1, 0.95, 0);
    put(t, "LKnee", 0.1, 0.5, 0), put(t, "RKnee", -0.1, 0.5, 0);
    put(t, "LFoot", 0.1, 0.05, 0), put(t, "RFoot", -0.1, 0.05, 0);
    put(t, "Spine", 0, 1.2, 0), put(t, "Thorax", 0, 1.45, 0), put(t, "Neck", 0, 1.55, 0.05);
    put(t, "Head", 0, 1.7, 0);
    put(t, "LShoulder", 0.18, 1.42, 0), put(t, "RShoulder", -0.18, 1.42, 0);
    put(t, "LElbow", 0.45, 1.42, 0), put(t, "RElbow", -0.45, 1.42, 0);
    put(t, "LWrist", 0.7, 1.42, 0), put(t, "RWrist", -0.7, 1.42, 0);
  }
  return human_frames_from_keypoint_set(set, kp.data(), frames, 30, "y");
}

RenderOptions small_options() {
  RenderOptions o;
  o.width = 320;
  o.height = 180;
  o.sheet_frames = 6;
  o.sheet_columns = 3;
  o.sheet_scale = 0.5;
  o.title = "test";
  return o;
}

struct VideoInfo {
  int frames = -1, width = -1, height = -1, decoded = 0;
};
VideoInfo reopen(const std::string& path) {
  cv::VideoCapture c(path);
  VideoInfo v;
  if (!c.isOpened()) return v;
  v.frames = int(c.get(cv::CAP_PROP_FRAME_COUNT));
  v.width = int(c.get(cv::CAP_PROP_FRAME_WIDTH));
  v.height = int(c.get(cv::CAP_PROP_FRAME_HEIGHT));
  cv::Mat f;
  while (c.read(f)) ++v.decoded;
  return v;
}

int files_in(const std::string& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.is_regular_file();
  return n;
}

cv::Vec3b pixel_at(const cv::Mat& img, const Eigen::Vector2d& px) {
  return img.at<cv::Vec3b>(int(std::lround(px.y())), int(std::lround(px.x())));
}

Eigen::Vector2d project1(const data::Camera& cam, const Eigen::Vector3d& p) {
  Eigen::Vector2d px;
  data::project(cam, &p, 1, &px);
  return px;
}

}  // namespace

TEST(RenderLimits, ProximityIsZeroMidRangeAndOneAtALimit) {
  Joint j;
  j.lower = -1, j.upper = 2;
  EXPECT_NEAR(limit_proximity(j, 0.5), 0, 1e-12);
  EXPECT_NEAR(limit_proximity(j, 2), 1, 1e-12);
  EXPECT_NEAR(limit_proximity(j, -1), 1, 1e-12);
  EXPECT_NEAR(limit_proximity(j, 3), 1, 1e-12);   // beyond: clamped
  EXPECT_NEAR(limit_proximity(j, 1.25), 0.5, 1e-12);
  j.bounded = false;
  EXPECT_EQ(limit_proximity(j, 100), 0);
}

TEST(RenderLimits, ColourRunsGreenYellowRed) {
  EXPECT_EQ(proximity_colour(0), cv::Scalar(0, 255, 0));
  EXPECT_EQ(proximity_colour(0.5), cv::Scalar(0, 255, 255));
  EXPECT_EQ(proximity_colour(1), cv::Scalar(0, 0, 255));
  EXPECT_EQ(proximity_colour(7), cv::Scalar(0, 0, 255));
  EXPECT_EQ(proximity_colour(NAN), cv::Scalar(0, 255, 0));
}

TEST(RenderPixels, JointAtItsLimitIsRedAndMidRangeIsGreen) {
  const RobotModel m = arm();
  const Trajectory tr = arm_trajectory(5, -1.0, 0.0);  // last frame: j1 at its lower limit, j2 mid-range
  RenderOptions o;
  o.width = 640, o.height = 360;
  const FrameView v = side_by_side_frame(nullptr, &m, &tr, o, 4);
  ASSERT_EQ(v.image.cols, 640);
  ASSERT_EQ(v.image.rows, 360);
  EXPECT_EQ(v.frames, 5);
  RobotData d(m);
  Eigen::VectorXd q = tr.q.col(4);
  forward_kinematics(m, d, tr.base[4], q);
  const Eigen::Vector2d j1 = project1(v.camera, d.link_pose[m.link_index("upper")].p + v.robot_offset);
  const Eigen::Vector2d j2 = project1(v.camera, d.link_pose[m.link_index("lower")].p + v.robot_offset);
  const cv::Vec3b red = pixel_at(v.image, j1), green = pixel_at(v.image, j2);
  EXPECT_GT(red[2], 150) << "j1 at its limit: " << red;
  EXPECT_LT(red[1], 40);
  EXPECT_LT(red[0], 40);
  EXPECT_GT(green[1], 150) << "j2 at mid-range: " << green;
  EXPECT_LT(green[2], 40);
  EXPECT_LT(green[0], 40);
  // Between two joints lies a link (light grey), not background.
  const cv::Vec3b link = pixel_at(v.image, 0.5 * (j1 + j2));
  EXPECT_GT(link[0], 120);
  EXPECT_GT(link[1], 120);
  EXPECT_GT(link[2], 120);
}

TEST(RenderPixels, HumanKeypointsAreDrawnWhereTheCameraProjectsThem) {
  const HumanFrames h = standing_human(3);
  const RobotModel m = arm();
  const Trajectory tr = arm_trajectory(3, 0.5, 0.5);
  RenderOptions o;
  o.width = 640, o.height = 360;
  const FrameView v = side_by_side_frame(&h, &m, &tr, o, 1);
  const HumanFrames a = aligned_to_robot_world(h);
  // Facing +x after alignment: the left wrist is on +y, the figure on the floor.
  const int lw = int(std::find(a.names.begin(), a.names.end(), "LWrist") - a.names.begin());
  const int rw = int(std::find(a.names.begin(), a.names.end(), "RWrist") - a.names.begin());
  EXPECT_GT(a.at(0, lw).y(), 0.5);
  EXPECT_LT(a.at(0, rw).y(), -0.5);
  double lowest = INFINITY;
  for (const auto& p : a.positions) lowest = std::min(lowest, p.z());
  EXPECT_NEAR(lowest, 0, 1e-9);
  // The human stands left of the robot in the picture.
  EXPECT_LT(v.human_offset.y(), 0);
  EXPECT_GT(v.robot_offset.y(), 0);
  const Eigen::Vector2d left_wrist = project1(v.camera, a.at(1, lw) + v.human_offset);
  const Eigen::Vector2d right_wrist = project1(v.camera, a.at(1, rw) + v.human_offset);
  EXPECT_GT(left_wrist.x(), right_wrist.x()) << "facing the camera, the subject's left is on the image's right";
  const cv::Vec3b lc = pixel_at(v.image, left_wrist), rc = pixel_at(v.image, right_wrist);
  EXPECT_GT(lc[0], lc[2] + 60) << "left side is blue: " << lc;
  EXPECT_GT(rc[2], rc[0] + 60) << "right side is orange: " << rc;
  // The robot is right of the human.
  RobotData d(m);
  Eigen::VectorXd q = tr.q.col(1);
  forward_kinematics(m, d, tr.base[1], q);
  EXPECT_GT(project1(v.camera, d.link_pose[m.link_index("lower")].p + v.robot_offset).x(), left_wrist.x());
}

TEST(RenderFiles, SideBySideVideoAndSheetHaveTheExpectedFramesAndSize) {
  test::TempDir dir;
  const HumanFrames h = standing_human(20);  // 20 frames at 30 fps
  const RobotModel m = arm();
  const Trajectory tr = arm_trajectory(16, 1.0, -0.5);
  const RenderOptions o = small_options();
  const RenderSummary s = render_side_by_side(h, m, tr, o, dir.file("x.mp4"), dir.file("x.png"));
  EXPECT_EQ(s.frames, 20);  // the longer stream
  const VideoInfo v = reopen(dir.file("x.mp4"));
  EXPECT_EQ(v.frames, 20);
  EXPECT_EQ(v.decoded, 20);
  EXPECT_EQ(v.width, 320);
  EXPECT_EQ(v.height, 180);
  const cv::Mat sheet = cv::imread(dir.file("x.png"));
  ASSERT_FALSE(sheet.empty());
  EXPECT_EQ(sheet.cols, s.sheet_width);
  EXPECT_EQ(sheet.rows, s.sheet_height);
  // 6 tiles of 160 x 90 in 3 columns, 2 px gaps, a header and a legend band.
  EXPECT_EQ(sheet.cols, 3 * 160 + 4 * 2);
  EXPECT_GT(sheet.rows, 2 * 90);
  EXPECT_EQ(files_in(dir.path()), 2) << "no temp files left";
}

TEST(RenderFiles, FrameRateResamplesTheClip) {
  test::TempDir dir;
  const RobotModel m = arm();
  Trajectory tr = arm_trajectory(61, 1.0, 0.0);  // 2 s at 30 fps
  RenderOptions o = small_options();
  o.fps = 15;
  EXPECT_EQ(render_robot(m, tr, o, dir.file("r.mp4"), "").frames, 31);
  EXPECT_EQ(reopen(dir.file("r.mp4")).frames, 31);
  EXPECT_FALSE(fs::exists(dir.file("r.png")));
}

TEST(RenderFiles, WithoutAnMp4EncoderTheVideoIsMotionJpegAvi) {
  test::TempDir dir;
  const RobotModel m = arm();
  const Trajectory tr = arm_trajectory(8, 1.0, 0.0);
  ::setenv("STICKBOT_VIDEO_CODECS", "MJPG", 1);  // as a build without avc1/mp4v would fall back
  RenderSummary s;
  try {
    s = render_robot(m, tr, small_options(), dir.file("r.mp4"), "");
  } catch (...) {
    ::unsetenv("STICKBOT_VIDEO_CODECS");
    throw;
  }
  ::unsetenv("STICKBOT_VIDEO_CODECS");
  EXPECT_EQ(s.codec, "MJPG");
  EXPECT_EQ(s.video, dir.file("r.avi"));
  EXPECT_FALSE(fs::exists(dir.file("r.mp4")));
  EXPECT_EQ(reopen(dir.file("r.avi")).decoded, 8);
  EXPECT_EQ(files_in(dir.path()), 1);
  // Back to the default list: H.264 or MPEG-4 in the .mp4.
  const RenderSummary d = render_robot(m, tr, small_options(), dir.file("d.mp4"), "");
  EXPECT_TRUE(d.codec == "avc1" || d.codec == "mp4v") << d.codec;
  EXPECT_EQ(d.video, dir.file("d.mp4"));
}

TEST(RenderFiles, LiftingOverlayWritesVideoAndSheet) {
  test::TempDir dir;
  LiftingOverlayInput in;
  in.set = data::load_keypoint_set("h36m17");
  const int K = in.set.size(), T = 12;
  in.frames = T;
  in.camera.R << 1, 0, 0, 0, 0, -1, 0, 1, 0;  // looking along +y of a z-up world
  in.camera.T = Eigen::Vector3d(0, -4, 1);
  const HumanFrames h = standing_human(T);  // z-up world, 4 m in front of the camera
  for (int t = 0; t < T; ++t)
    for (int k = 0; k < K; ++k) {
      const Eigen::Vector3d w = h.at(t, k);
      const Eigen::Vector3d c = to_camera(in.camera, w);
      for (int d = 0; d < 3; ++d) in.truth.push_back(float(c[d]));
      Eigen::Vector2d px;
      data::project(in.camera, &w, 1, &px);
      in.keypoints2d.push_back(float(px.x())), in.keypoints2d.push_back(float(px.y()));
    }
  // Prediction = truth, root-relative, 1 cm off on every coordinate -> MPJPE sqrt(3) cm.
  in.predicted = in.truth;
  for (int t = 0; t < T; ++t) {
    const float* root = &in.truth[(size_t(t) * K + in.set.origin) * 3];
    const float r[3] = {root[0], root[1], root[2]};
    for (int k = 0; k < K; ++k)
      for (int d = 0; d < 3; ++d) in.predicted[(size_t(t) * K + k) * 3 + d] -= r[d] - (k == in.set.origin ? 0.f : 0.01f);
  }
  in.label = "synthetic";
  const RenderOptions o = small_options();
  const RenderSummary s = render_lifting_overlay(in, o, dir.file("lift.mp4"), dir.file("lift.png"));
  EXPECT_EQ(s.frames, T);
  EXPECT_EQ(reopen(dir.file("lift.mp4")).frames, T);
  EXPECT_FALSE(cv::imread(dir.file("lift.png")).empty());
  // Without ground truth the root is fitted to the 2D keypoints; it still renders.
  in.truth.clear();
  EXPECT_EQ(render_lifting_overlay(in, o, "", dir.file("fit.png")).frames, T);
  // Sizes that disagree fail before anything is written.
  in.predicted.pop_back();
  EXPECT_THROW(render_lifting_overlay(in, o, dir.file("bad.mp4"), dir.file("bad.png")), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir.file("bad.mp4")));
  EXPECT_EQ(files_in(dir.path()), 3);
}

TEST(RenderErrors, BadInputFailsAndLeavesNothing) {
  test::TempDir dir;
  const RobotModel m = arm();
  const Trajectory tr = arm_trajectory(4, 0.5, 0.5);
  RenderOptions o = small_options();
  EXPECT_THROW(render_robot(m, tr, o, "", ""), std::invalid_argument);                          // no output
  EXPECT_THROW(render_robot(m, tr, o, dir.file("x.avi"), ""), std::invalid_argument);           // extension
  EXPECT_THROW(render_robot(m, tr, o, dir.file("no/such/x.mp4"), ""), std::invalid_argument);   // folder
  EXPECT_THROW(render_robot(m, tr, o, dir.file("x.mp4"), dir.file("x.jpg")), std::invalid_argument);
  Trajectory wrong = tr;
  wrong.q.conservativeResize(1, Eigen::NoChange);
  EXPECT_THROW(render_robot(m, wrong, o, dir.file("x.mp4"), ""), std::invalid_argument);  // joints != robot
  Trajectory empty;
  empty.q.resize(2, 0);
  EXPECT_THROW(render_robot(m, empty, o, dir.file("x.mp4"), ""), std::invalid_argument);
  Trajectory nan = tr;
  nan.q(1, 2) = NAN;
  EXPECT_THROW(render_robot(m, nan, o, dir.file("x.mp4"), ""), std::invalid_argument);
  HumanFrames h = standing_human(3);
  h.positions.pop_back();
  EXPECT_THROW(render_human(h, o, dir.file("x.mp4"), ""), std::invalid_argument);
  h = standing_human(3);
  h.edges.emplace_back(0, 99);
  EXPECT_THROW(render_human(h, o, dir.file("x.mp4"), ""), std::invalid_argument);
  o.width = 321;  // H.264 needs even sizes
  EXPECT_THROW(render_robot(m, tr, o, dir.file("x.mp4"), ""), std::invalid_argument);
  o = small_options();
  o.fps = 0;
  EXPECT_THROW(render_robot(m, tr, o, dir.file("x.mp4"), ""), std::invalid_argument);
  EXPECT_EQ(files_in(dir.path()), 0);
  // An existing file is left untouched by a failed render.
  std::FILE* f = std::fopen(dir.file("keep.mp4").c_str(), "w");
  std::fputs("old", f);
  std::fclose(f);
  EXPECT_THROW(render_robot(m, nan, small_options(), dir.file("keep.mp4"), ""), std::invalid_argument);
  EXPECT_EQ(fs::file_size(dir.file("keep.mp4")), 3u);
  EXPECT_EQ(files_in(dir.path()), 1);
}

TEST(RenderRobots, AuthoredG1RendersOnTheFloor) {
  // models/robots/g1_29dof.urdf is in the repository: no ../shared needed.
  const RobotModel m = load_robot("g1_29dof", true);
  Trajectory tr;
  tr.fps = 30;
  for (const auto& j : m.joints) tr.joint_names.push_back(j.name);
  // Every joint at the middle of its range (the neutral zero pose is near several limits: a
  // straight knee is at its lower one).
  Eigen::VectorXd mid(m.nq());
  for (int j = 0; j < m.nq(); ++j)
    mid[j] = m.joints[j].bounded ? 0.5 * (m.joints[j].lower + m.joints[j].upper) : 0.0;
  tr.q = mid.replicate(1, 3);
  Pose base;
  base.p = Eigen::Vector3d(0, 0, 0.79);
  tr.base.assign(3, base);
  RenderOptions o;
  o.width = 640, o.height = 360;
  const FrameView v = side_by_side_frame(nullptr, &m, &tr, o, 0);
  EXPECT_EQ(v.frames, 3);
  EXPECT_EQ(v.robot_offset.z(), 0) << "a floating-base robot above the floor is not lifted";
  // Mid-range: every joint dot is green.
  RobotData d(m);
  Eigen::VectorXd q = tr.q.col(0);
  forward_kinematics(m, d, tr.base[0], q);
  int green = 0;
  for (const auto& j : m.joints) {
    const cv::Vec3b c = pixel_at(v.image, project1(v.camera, d.link_pose[j.link].p));
    green += c[1] > 150 && c[2] < 60;
  }
  EXPECT_GE(green, m.nq() * 3 / 4) << "most joint centres show their green dot (a few overlap)";
}

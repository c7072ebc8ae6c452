// BVH: the 174 Bandai clips, exact read-write-read round trip, odd formatting, AMC -> BVH.
#include <gtest/gtest.h>

#include <filesystem>

#include "data/amc.h"
#include "data/asf.h"
#include "data/bvh.h"
#include "data/error.h"
#include "data/fk.h"
#include "data/rotation.h"
#include "tests/common/paths.h"
#include "tests/data/test_util.h"

namespace fs = std::filesystem;
using namespace stickbot::data;

namespace {

const char* kSmall =
    "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation Zrotation\n"
    "  JOINT Chest\n  {\n    OFFSET 0 20 0\n    CHANNELS 3 Xrotation Zrotation Yrotation\n"
    "    End Site\n    {\n      OFFSET 0 30 0\n    }\n  }\n"
    "  JOINT Leg\n  {\n    OFFSET 10 -5 0\n    CHANNELS 3 Zrotation Yrotation Xrotation\n"
    "    JOINT Shin\n    {\n      OFFSET 0 -45 0\n      CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "      End Site\n      {\n        OFFSET 0 -45 0\n      }\n    }\n  }\n}\n"
    "MOTION\nFrames: 3\nFrame Time: 0.01\n"
    "1 90 2 10 20 30 5 -5 15 100 -170 80 45 10 -30\n"
    "2 91 3 11 21 31 6 -4 16 120 -175 85 50 15 -35\n"
    "3 92 4 12 22 32 7 -3 17 140 180 90 55 20 -40\n";

double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double m = 0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

double max_pos_diff(const Poses& a, const Poses& b) {
  double m = 0;
  for (size_t i = 0; i < a.position.size(); ++i) m = std::max(m, (a.position[i] - b.position[i]).norm());
  return m;
}

}  // namespace

TEST(Bvh, ParsesChannelsOffsetsAndUnits) {
  const BvhClip b = parse_bvh("small.bvh", kSmall, 0.01);
  ASSERT_EQ(b.skeleton.size(), 6);
  EXPECT_EQ(b.skeleton.joints[2].name, "Chest_end");
  EXPECT_TRUE(b.end_site[2]);
  EXPECT_EQ(b.num_channels, 15);
  EXPECT_EQ(b.frames, 3);
  EXPECT_NEAR(b.skeleton.joints[1].offset.y(), 0.2, 1e-15);
  EXPECT_NEAR(b.values[1], 0.9, 1e-15);             // Yposition in metres
  EXPECT_NEAR(b.values[3], 10 * kDeg, 1e-15);       // Yrotation in radians
  // rotation channels compose in the listed order: Y then X then Z, outer first
  const SkeletalClip clip = bvh_to_clip(b);
  const Eigen::Matrix3d R = axis_rotation(1, 10 * kDeg) * axis_rotation(0, 20 * kDeg) * axis_rotation(2, 30 * kDeg);
  EXPECT_LT((clip.motion.at(0, 0).toRotationMatrix() - R).norm(), 1e-12);
  EXPECT_NEAR(clip.motion.fps, 100, 1e-9);
}

TEST(Bvh, GuessesUnitsWithAWarning) {
  const BvhClip b = parse_bvh("small.bvh", kSmall);  // longest path 30+20+5+10+45+45 ~ 150 -> cm
  EXPECT_DOUBLE_EQ(b.metres_per_unit, 0.01);
  EXPECT_NE(b.warning.find("guessed cm"), std::string::npos);
}

TEST(Bvh, OddFormattingReadsTheSame) {
  std::string odd = kSmall;
  std::string crlf;
  for (char c : odd) {
    if (c == '\n') crlf += "\r\n";
    else if (c == ' ') crlf += " \t ";
    else crlf += c;
  }
  const BvhClip a = parse_bvh("a.bvh", kSmall, 0.01), b = parse_bvh("b.bvh", crlf, 0.01);
  EXPECT_EQ(max_diff(a.values, b.values), 0.0);
  EXPECT_EQ(a.skeleton.names(), b.skeleton.names());
}

TEST(Bvh, RoundTripIsExact) {
  const BvhClip a = parse_bvh("small.bvh", kSmall, 0.01);
  const BvhClip b = parse_bvh("again.bvh", format_bvh(a, 0.01), 0.01);
  EXPECT_LT(max_diff(a.values, b.values), 1e-12);
  EXPECT_EQ(a.skeleton.names(), b.skeleton.names());
  EXPECT_EQ(a.channels, b.channels);
  // written in metres, read in metres: the same motion
  const BvhClip c = parse_bvh("m.bvh", format_bvh(a, 1.0), 1.0);
  EXPECT_LT(max_diff(a.values, c.values), 1e-12);
}

TEST(Bvh, FromClipPreservesTheMotion) {
  const SkeletalClip a = bvh_to_clip(parse_bvh("small.bvh", kSmall, 0.01));
  for (const char* order : {"ZXY", "XYZ", "YZX", "ZYX", "XZY", "YXZ"}) {
    const BvhClip w = bvh_from_clip(a, order);
    const SkeletalClip b = bvh_to_clip(parse_bvh("w.bvh", format_bvh(w, 1), 1));
    EXPECT_LT(max_pos_diff(forward_kinematics(a.skeleton, a.motion), forward_kinematics(b.skeleton, b.motion)), 1e-9) << order;
    for (size_t i = 0; i < a.motion.rotation.size(); ++i)
      EXPECT_LT(a.motion.rotation[i].angularDistance(b.motion.rotation[i]), 1e-9) << order;
  }
}

TEST(Bvh, Bandai174ClipsParseAndRoundTrip) {
  STICKBOT_REQUIRE_SHARED(shared);
  int n = 0;
  double worst_values = 0, worst_len = 0;
  long frames = 0;
  for (const auto& e : fs::directory_iterator(shared + "/data/bandai1")) {
    if (e.path().extension() != ".bvh") continue;
    const BvhClip a = read_bvh(e.path().string());
    EXPECT_DOUBLE_EQ(a.metres_per_unit, 0.01) << e.path();  // SOURCE.md: centimetres
    EXPECT_EQ(a.skeleton.size(), 27) << e.path();           // joint_Root + 21 joints + 5 End Sites
    EXPECT_NEAR(1.0 / a.frame_time, 30, 0.01);
    frames += a.frames;
    if (n++ % 10 == 0) {
      const BvhClip b = parse_bvh("rt.bvh", format_bvh(a, 0.01), 0.01);
      worst_values = std::max(worst_values, max_diff(a.values, b.values));
      // bones keep their length when position channels do not move them
      const SkeletalClip clip = bvh_to_clip(a);
      const Poses p = forward_kinematics(clip.skeleton, clip.motion);
      for (int j = 1; j < p.joints; ++j) {
        const int par = clip.skeleton.joints[j].parent;
        if (par == 0) continue;  // Hips carries the root motion
        const double len0 = (p.pos(0, j) - p.pos(0, par)).norm();
        for (int t = 0; t < p.frames; ++t) worst_len = std::max(worst_len, std::abs((p.pos(t, j) - p.pos(t, par)).norm() - len0));
      }
    }
  }
  EXPECT_EQ(n, 174);
  EXPECT_GT(frames, 10000);
  EXPECT_LT(worst_values, 1e-6);
  EXPECT_LT(worst_len, 1e-3);  // the publisher's position channels wobble by float rounding (metres)
}

TEST(Bvh, AmcToBvhKeepsEveryJointPosition) {
  STICKBOT_REQUIRE_SHARED(shared);
  const AcclaimSkeleton asf = read_asf(shared + "/data/hdm05/asf/HDM_dg.asf");
  const SkeletalClip a = read_amc(shared + "/data/hdm05/amc/HDM_dg_squat1Reps_025_120.amc", asf, 120);
  stickbot::test::TempDir tmp;
  write_bvh(tmp.file("x.bvh"), bvh_from_clip(a), 0.01);
  const SkeletalClip b = bvh_to_clip(read_bvh(tmp.file("x.bvh"), 0.01));
  ASSERT_EQ(a.skeleton.size(), b.skeleton.size());
  const Poses pa = forward_kinematics(a.skeleton, a.motion), pb = forward_kinematics(b.skeleton, b.motion);
  double worst = 0;  // the writer orders joints depth-first: compare by name
  for (int j = 0; j < a.skeleton.size(); ++j) {
    const int k = b.skeleton.find(a.skeleton.joints[j].name);
    ASSERT_GE(k, 0) << a.skeleton.joints[j].name;
    for (int t = 0; t < pa.frames; ++t) worst = std::max(worst, (pa.pos(t, j) - pb.pos(t, k)).norm());
  }
  EXPECT_LT(worst, 1e-6);
}

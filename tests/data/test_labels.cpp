// Twist labels: pure twist -> theta, pure swing -> 0, invariance to a global rotation, the STONES
// variant, HDM05 facts (knee hinge -> shank twist 0; forearm twist = wrapped wrist ry), flexion,
// discontinuity repair and masks.
#include <gtest/gtest.h>

#include <random>

#include "data/amc.h"
#include "data/asf.h"
#include "data/bvh.h"
#include "data/discontinuity.h"
#include "data/fk.h"
#include "data/keypoint_set.h"
#include "data/labels.h"
#include "data/rotation.h"
#include "tests/common/paths.h"

using namespace stickbot::data;

namespace {

// A T-pose body: root, hips, legs down, spine up, arms along +-X (the Acclaim rest pose shape).
SkeletalClip toy_body(int frames) {
  SkeletalClip c;
  auto add = [&](const char* n, const char* parent, Eigen::Vector3d off) {
    c.skeleton.joints.push_back({n, parent ? c.skeleton.find(parent) : -1, off});
  };
  add("root", nullptr, {0, 0, 0});
  add("spine", "root", {0, 0.1, 0});
  add("lclav", "spine", {0, 0.4, 0});
  add("lhum", "lclav", {0.15, 0, 0});
  add("lrad", "lhum", {0.3, 0, 0});
  add("lwri", "lrad", {0.25, 0, 0});
  add("lwri_end", "lwri", {0.08, 0, 0});
  add("rclav", "spine", {0, 0.4, 0});
  add("rhum", "rclav", {-0.15, 0, 0});
  add("rrad", "rhum", {-0.3, 0, 0});
  add("rwri", "rrad", {-0.25, 0, 0});
  add("rwri_end", "rwri", {-0.08, 0, 0});
  add("lhip", "root", {0.1, -0.05, 0});
  add("lfem", "lhip", {0, 0, 0});
  add("ltib", "lfem", {0, -0.42, 0});
  add("lfoot", "ltib", {0, -0.4, 0});
  add("rhip", "root", {-0.1, -0.05, 0});
  add("rfem", "rhip", {0, 0, 0});
  add("rtib", "rfem", {0, -0.42, 0});
  add("rfoot", "rtib", {0, -0.4, 0});
  c.skeleton.validate();
  c.motion.fps = 100;
  c.motion.resize(frames, c.skeleton.size());
  return c;
}

SkeletonMap toy_map() {
  return parse_map("toy.json", R"({"name": "toy", "landmarks": {},
    "limbs": {
      "upperarm_l": {"segment": "lhum", "parent": "lclav", "from": "lhum", "to": "lrad"},
      "upperarm_r": {"segment": "rhum", "parent": "rclav", "from": "rhum", "to": "rrad"},
      "forearm_l": {"segment": "lwri", "parent": "lhum", "from": "lrad", "to": "lwri"},
      "forearm_r": {"segment": "rwri", "parent": "rhum", "from": "rrad", "to": "rwri"},
      "thigh_l": {"segment": "lfem", "parent": "lhip", "from": "lfem", "to": "ltib"},
      "thigh_r": {"segment": "rfem", "parent": "rhip", "from": "rfem", "to": "rtib"},
      "shank_l": {"segment": "ltib", "parent": "lfem", "from": "ltib", "to": "lfoot"},
      "shank_r": {"segment": "rtib", "parent": "rfem", "from": "rtib", "to": "rfoot"}},
    "lateral": {"from": "rhip", "to": "lhip"}})");
}

Eigen::Quaterniond aa(double angle, Eigen::Vector3d axis) { return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized())); }

Labels labels_of(const SkeletalClip& c, TwistMethod m = TwistMethod::SwingTwist) {
  const LabelSetup s = setup_labels(c.skeleton, toy_map());
  Labels L;
  compute_labels(s, forward_kinematics(c.skeleton, c.motion), m, L);
  return L;
}

}  // namespace

TEST(Twist, SwingTwistDecompositionBasics) {
  const Eigen::Vector3d a(0.3, -0.2, 0.9);
  for (double th : {-3.0, -1.0, 0.0, 0.5, 2.5, kPi}) {
    EXPECT_NEAR(twist_angle(aa(th, a), a.normalized()), wrap_angle(th), 1e-12);
    // a swing about a perpendicular axis before the twist does not change it
    const Eigen::Vector3d perp = a.cross(Eigen::Vector3d(1, 0, 0)).normalized();
    EXPECT_NEAR(wrap_angle(twist_angle(aa(1.1, perp) * aa(th, a), a.normalized()) - th), 0, 1e-12);
    EXPECT_NEAR(twist_angle(aa(th, perp), a.normalized()), 0, 1e-12);
  }
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);  // (-pi, pi]
}

TEST(Twist, PureTwistGivesThetaPureSwingGivesZero) {
  SkeletalClip c = toy_body(1);
  const double theta = 0.7;
  const int lhum = c.skeleton.find("lhum"), rfem = c.skeleton.find("rfem"), lwri = c.skeleton.find("lwri");
  c.motion.at(0, lhum) = aa(theta, {1, 0, 0});              // upper arm about its long axis (+X)
  c.motion.at(0, rfem) = aa(-1.2, {0, -1, 0});              // thigh about its long axis (down)
  c.motion.at(0, lwri) = aa(2.0, {1, 0, 0});                // forearm (wrist joint) twist
  Labels L = labels_of(c);
  EXPECT_NEAR(L.twist[0], theta, 1e-12);       // upperarm_l
  EXPECT_NEAR(L.twist[5], -1.2, 1e-12);        // thigh_r
  EXPECT_NEAR(L.twist[2], 2.0, 1e-12);         // forearm_l: relative to the upper arm, which twisted too
  EXPECT_NEAR(L.arm_total[0], wrap_angle(theta + 2.0), 1e-12);
  // pure swings: arm raised forward, thigh flexed, elbow bent
  SkeletalClip s = toy_body(1);
  s.motion.at(0, lhum) = aa(1.0, {0, 0, 1});
  s.motion.at(0, c.skeleton.find("lrad")) = aa(1.3, {0, 1, 0});
  s.motion.at(0, rfem) = aa(-1.0, {1, 0, 0});
  L = labels_of(s);
  for (int l = 0; l < kLimbs; ++l) EXPECT_NEAR(L.twist[l], 0, 1e-12) << kLimbNames[l];
  EXPECT_NEAR(L.flexion[0], 1.3, 1e-12);  // elbow_l
}

TEST(Twist, InvariantToAGlobalRotationOfTheBody) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  SkeletalClip c = toy_body(20);
  for (int t = 0; t < 20; ++t)
    for (int j = 1; j < c.skeleton.size(); ++j) c.motion.at(t, j) = aa(1.5 * u(rng), {u(rng), u(rng), u(rng)});
  SkeletalClip r = c;
  for (int t = 0; t < 20; ++t) r.motion.at(t, 0) = aa(3 * u(rng), {u(rng), u(rng), u(rng)});
  for (TwistMethod m : {TwistMethod::SwingTwist, TwistMethod::StonesProjection}) {
    const Labels a = labels_of(c, m), b = labels_of(r, m);
    for (size_t i = 0; i < a.twist.size(); ++i)
      if (std::isfinite(a.twist[i])) {
        EXPECT_NEAR(wrap_angle(a.twist[i] - b.twist[i]), 0, 1e-9);
      }
    for (size_t i = 0; i < a.flexion.size(); ++i) EXPECT_NEAR(a.flexion[i], b.flexion[i], 1e-9);
  }
}

TEST(Twist, StonesProjectionAgreesForLegsAndIsSingularForTPoseArms) {
  SkeletalClip c = toy_body(1);
  c.motion.at(0, c.skeleton.find("lfem")) = aa(0.4, {0, -1, 0});
  const Labels L = labels_of(c, TwistMethod::StonesProjection);
  EXPECT_NEAR(L.twist[4], 0.4, 1e-12);                          // thigh_l: same as swing-twist
  EXPECT_TRUE(std::isnan(L.twist[0]));                          // arm along the lateral axis
  EXPECT_TRUE(L.mask[0] & kMaskSingular);
}

TEST(Twist, DiscontinuityRepairAndMask) {
  Labels L;
  L.frames = 100;
  L.twist.assign(100 * kLimbs, 0.0);
  L.flexion.assign(100 * 4, 1.0);
  L.arm_total.assign(200, 0.0);
  L.mask.assign(100 * kLimbs, 0);
  for (int t = 0; t < 100; ++t) {
    const double smooth = 0.01 * t;
    L.twist[t * kLimbs + 4] = wrap_angle(smooth + (t >= 40 && t < 60 ? kPi : 0));    // thigh_l flips for 20 frames
    L.twist[t * kLimbs + 0] = smooth + (t >= 50 ? 0.8 : 0);                           // upper arm jumps 46 deg
    L.twist[t * kLimbs + 2] = -smooth - (t >= 50 ? 0.8 : 0);                          // forearm opposite
    L.twist[t * kLimbs + 6] = 3.1 + 0.002 * t;                                         // crosses +pi: no jump
  }
  const JumpReport r = repair_discontinuities(L, 100, {});
  EXPECT_EQ(r.limbs[4].jumps, 2);
  EXPECT_EQ(r.limbs[4].flips_repaired, 2);
  for (int t = 0; t < 100; ++t) EXPECT_NEAR(wrap_angle(L.twist[t * kLimbs + 4] - 0.01 * t), 0, 1e-12) << t;
  EXPECT_TRUE(L.mask[45 * kLimbs + 4] & kMaskRepaired);
  EXPECT_EQ(r.limbs[0].jumps, 1);
  EXPECT_EQ(r.limbs[0].flips_repaired, 0);
  EXPECT_TRUE(L.mask[50 * kLimbs + 0] & kMaskJump);
  EXPECT_FALSE(L.mask[20 * kLimbs + 0] & kMaskJump);
  EXPECT_EQ(r.limbs[6].jumps, 0);
  EXPECT_NEAR(L.arm_total[60 * 2 + 0], 0, 1e-12);  // the sum stays continuous
}

TEST(Twist, Hdm05KneeHingeAndWristTwist) {
  STICKBOT_REQUIRE_SHARED(shared);
  const AcclaimSkeleton asf = read_asf(shared + "/data/hdm05/asf/HDM_bk.asf");
  std::vector<double> raw;
  const SkeletalClip c = read_amc(shared + "/data/hdm05/amc/HDM_bk_rotateArmsBothBackward1Reps_005_120.amc", asf, 120, &raw);
  const SkeletonMap map = load_map("acclaim");
  const LabelSetup s = setup_labels(c.skeleton, map);
  Labels L;
  compute_labels(s, forward_kinematics(c.skeleton, c.motion), TwistMethod::SwingTwist, L);
  const AmcColumns cols = amc_columns(asf);
  const int lwrist = asf.find("lwrist"), rwrist = asf.find("rwrist");
  double shank = 0, wrist = 0;
  for (int t = 0; t < L.frames; ++t) {
    shank = std::max({shank, std::abs(L.twist[t * kLimbs + 6]), std::abs(L.twist[t * kLimbs + 7])});
    // the wrist bone's single dof (ry) is the twist about the forearm's long axis; its local y
    // axis points from the hand to the elbow (axis -90/90 XYZ), so twist = -ry. The forearm axis
    // (radius) and the wrist bone's direction differ by ~0.05 deg, hence the tolerance
    const double ry_l = raw[size_t(t) * cols.total + cols.first[lwrist]];
    const double ry_r = raw[size_t(t) * cols.total + cols.first[rwrist]];
    wrist = std::max({wrist, std::abs(wrap_angle(L.twist[t * kLimbs + 2] + ry_l)), std::abs(wrap_angle(L.twist[t * kLimbs + 3] + ry_r))});
  }
  EXPECT_LT(shank, 1e-5);  // the knee axis is perpendicular to the tibia to the file's 6 digits
  EXPECT_LT(wrist, 0.01);
}

TEST(Twist, BandaiThighReferenceMakesStandingZero) {
  STICKBOT_REQUIRE_SHARED(shared);
  // Bandai's rest pose has the left thigh pointing up and the right one twisted half a turn; the
  // map's reference rotations make a standing subject's thigh twist small (without them the labels
  // sat near +-180 degrees, where a ~180 degree swing makes the twist ill-conditioned)
  const SkeletonMap map = load_map("bandai");
  for (const char* clip : {"bow_normal_001", "walk_normal_001", "bye_old_001", "guide_proud_001"}) {
    const SkeletalClip c = bvh_to_clip(read_bvh(shared + "/data/bandai1/dataset-1_" + clip + ".bvh", 0.01));
    Labels L;
    compute_labels(setup_labels(c.skeleton, map), forward_kinematics(c.skeleton, c.motion), TwistMethod::SwingTwist, L);
    for (int l : {4, 5}) EXPECT_LT(std::abs(L.twist[l]), 45 * kDeg) << clip << " " << kLimbNames[l] << " " << L.twist[l] / kDeg;
  }
}

// Twist labels: pure twist -> theta, pure swing -> 0, invariance to a global rotation, the STONES
// variant, HDM05 facts (knee hinge -> shank twist 0; forearm twist = wrapped wrist ry), flexion,
// discontinuity repair and masks, the arm half-turn branches (synthetic and HDM05 across actors).
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "data/amc.h"
#include "data/asf.h"
#include "data/bvh.h"
#include "data/discontinuity.h"
#include "data/fk.h"
#include "data/keypoint_set.h"
#include "data/labels.h"
#include "data/rotation.h"
#include "data/sequence.h"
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

// The toy skeleton's eight limbs and lateral axis, the tail of a map JSON object.
const std::string kToyLimbs = R"(
    "limbs": {
      "upperarm_l": {"segment": "lhum", "parent": "lclav", "from": "lhum", "to": "lrad"},
      "upperarm_r": {"segment": "rhum", "parent": "rclav", "from": "rhum", "to": "rrad"},
      "forearm_l": {"segment": "lwri", "parent": "lhum", "from": "lrad", "to": "lwri"},
      "forearm_r": {"segment": "rwri", "parent": "rhum", "from": "rrad", "to": "rwri"},
      "thigh_l": {"segment": "lfem", "parent": "lhip", "from": "lfem", "to": "ltib"},
      "thigh_r": {"segment": "rfem", "parent": "rhip", "from": "rfem", "to": "rtib"},
      "shank_l": {"segment": "ltib", "parent": "lfem", "from": "ltib", "to": "lfoot"},
      "shank_r": {"segment": "rtib", "parent": "rfem", "from": "rtib", "to": "rfoot"}},
    "lateral": {"from": "rhip", "to": "lhip"}})";

SkeletonMap toy_map() { return parse_map("toy.json", R"({"name": "toy", "landmarks": {},)" + kToyLimbs); }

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

namespace {

// T frames of labels: every twist 0, every joint bent 1 rad, no masks.
Labels still_labels(int T) {
  Labels L;
  L.frames = T;
  L.twist.assign(size_t(T) * kLimbs, 0.0);
  L.flexion.assign(size_t(T) * 4, 1.0);
  L.arm_total.assign(size_t(T) * 2, 0.0);
  L.mask.assign(size_t(T) * kLimbs, 0);
  return L;
}

}  // namespace

TEST(Twist, DiscontinuityRepairAndMask) {
  Labels L = still_labels(100);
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

namespace {

// Labels for the arm-branch tests: 120 frames at 120 fps, every limb 0 but the arms.
Labels arm_labels(double ua_l, double fa_l, double flex_l, double ua_r, double fa_r, double flex_r) {
  Labels L;
  L.frames = 120;
  L.twist.assign(size_t(L.frames) * kLimbs, 0.0);
  L.flexion.assign(size_t(L.frames) * 4, 0.5);
  L.arm_total.assign(size_t(L.frames) * 2, 0.0);
  L.mask.assign(size_t(L.frames) * kLimbs, 0);
  for (int t = 0; t < L.frames; ++t) {
    const double w = 0.1 * std::sin(0.05 * t);  // some motion
    L.twist[t * kLimbs + 0] = wrap_angle(ua_l + w);
    L.twist[t * kLimbs + 2] = wrap_angle(fa_l - w);
    L.twist[t * kLimbs + 1] = wrap_angle(ua_r - w);
    L.twist[t * kLimbs + 3] = wrap_angle(fa_r + w);
    L.flexion[t * 4 + 0] = flex_l;
    L.flexion[t * 4 + 1] = flex_r;
    for (int s = 0; s < 2; ++s) L.arm_total[t * 2 + s] = wrap_angle(L.twist[t * kLimbs + s] + L.twist[t * kLimbs + 2 + s]);
  }
  return L;
}

}  // namespace

TEST(Twist, ArmBranchesTurnAFlippedHandBackAndResolveTheStraightElbowSplit) {
  // left: elbow bent 90 deg, forearm twist 157 deg (a hand turned half a turn): forearm -> -23 deg,
  // the upper arm (fixed by the bent elbow) untouched, so the arm total changes by half a turn.
  // right: elbow straight, upper arm -120 / forearm +155 deg (the solver's split): both move half a
  // turn, the arm total stays.
  {
    Labels L = arm_labels(0.3, kPi - 0.4, 90 * kDeg, -2.1, 2.7, 5 * kDeg);
    const Labels before = L;
    const auto b = repair_arm_branches(L, 120, {});
    EXPECT_TRUE(b[0].bent);
    EXPECT_EQ(b[0].upper, 0);
    EXPECT_NEAR(b[0].fore, kPi, 1e-12);
    EXPECT_TRUE(b[0].hand_flip());
    EXPECT_FALSE(b[1].bent);
    EXPECT_NEAR(b[1].upper, kPi, 1e-12);
    EXPECT_NEAR(b[1].fore, kPi, 1e-12);
    EXPECT_FALSE(b[1].hand_flip());
    EXPECT_LT(b[0].cost_after, 0.5 * b[0].cost_before);
    for (int t = 0; t < L.frames; ++t) {
      EXPECT_NEAR(L.twist[t * kLimbs + 0], before.twist[t * kLimbs + 0], 1e-12);
      EXPECT_NEAR(wrap_angle(L.twist[t * kLimbs + 2] - before.twist[t * kLimbs + 2] - kPi), 0, 1e-12);
      EXPECT_LT(std::abs(L.twist[t * kLimbs + 2]), 0.6);
      EXPECT_NEAR(wrap_angle(L.arm_total[t * 2 + 0] - before.arm_total[t * 2 + 0] - kPi), 0, 1e-12);
      EXPECT_NEAR(wrap_angle(L.arm_total[t * 2 + 1] - before.arm_total[t * 2 + 1]), 0, 1e-12);  // total kept
      EXPECT_LT(std::abs(L.twist[t * kLimbs + 1]), 1.2);
      EXPECT_LT(std::abs(L.twist[t * kLimbs + 3]), 0.6);
      EXPECT_TRUE(L.mask[t * kLimbs + 2] & kMaskRepaired);
      EXPECT_FALSE(L.mask[t * kLimbs + 0] & kMaskRepaired);
      EXPECT_TRUE(L.mask[t * kLimbs + 1] & kMaskRepaired);
      EXPECT_FALSE(L.mask[t * kLimbs + 4] & kMaskRepaired);  // legs untouched
    }
  }
  // a bent elbow forbids the trade: the same right arm bent is a hand flip (forearm only)
  {
    Labels L = arm_labels(0.2, 1.2, 90 * kDeg, -2.1, 2.7, 60 * kDeg);
    const auto b = repair_arm_branches(L, 120, {});
    EXPECT_EQ(b[0].upper, 0);  // 69 deg of forearm twist is within the anatomical range: kept
    EXPECT_EQ(b[0].fore, 0);
    EXPECT_TRUE(b[1].hand_flip());
    EXPECT_NEAR(L.twist[3], wrap_angle(2.7 + kPi), 1e-12);
    EXPECT_NEAR(L.twist[1], -2.1, 1e-12);
  }
  // straight elbow, upper arm near rest, forearm out of range: a hand flip too (arm total -> pi)
  {
    Labels L = arm_labels(0.4, 2.5, 5 * kDeg, 0.1, -0.3, 5 * kDeg);
    const auto b = repair_arm_branches(L, 120, {});
    EXPECT_TRUE(b[0].hand_flip());
    EXPECT_EQ(b[1].fore, 0);
    EXPECT_EQ(b[1].upper, 0);
    EXPECT_NEAR(L.twist[2], wrap_angle(2.5 + kPi), 1e-12);
  }
  // borderline (forearm 100 deg): the gain rule keeps the source's branch
  {
    Labels L = arm_labels(0.0, 100 * kDeg, 90 * kDeg, 0.0, -100 * kDeg, 90 * kDeg);
    const auto b = repair_arm_branches(L, 120, {});
    EXPECT_EQ(b[0].fore, 0);
    EXPECT_EQ(b[1].fore, 0);
  }
}

// Upper arm and forearm turning half a turn together (the solver trading the twist as the elbow
// passes straight) is left alone and masked; a forearm turning alone is still a flip to undo.
TEST(Twist, ArmTwistTradeIsNotAFlip) {
  Labels L = still_labels(100);
  for (int t = 0; t < 100; ++t) {
    const double smooth = 0.01 * t;
    L.twist[t * kLimbs + 0] = wrap_angle(-2.0 + smooth + (t >= 50 ? kPi : 0));  // left: trade at frame 50
    L.twist[t * kLimbs + 2] = wrap_angle(2.5 - smooth + (t >= 51 ? kPi : 0));   // (the forearm a frame later)
    L.twist[t * kLimbs + 3] = wrap_angle(0.3 + smooth + (t >= 30 ? kPi : 0));   // right forearm alone: a flip
  }
  const Labels raw = L;
  const JumpReport r = repair_discontinuities(L, 100, {});
  EXPECT_EQ(r.limbs[0].trades, 1);
  EXPECT_EQ(r.limbs[2].trades, 1);
  EXPECT_EQ(r.limbs[0].flips_repaired, 0);
  EXPECT_EQ(r.limbs[3].flips_repaired, 1);
  EXPECT_EQ(r.limbs[3].trades, 0);
  for (int t = 0; t < 100; ++t) {
    for (int l : {0, 2}) {
      EXPECT_EQ(L.twist[t * kLimbs + l], raw.twist[t * kLimbs + l]) << t;  // not shifted
      EXPECT_FALSE(L.mask[t * kLimbs + l] & kMaskRepaired) << t;
    }
    EXPECT_NEAR(wrap_angle(L.twist[t * kLimbs + 3] - 0.3 - 0.01 * t), 0, 1e-12) << t;  // the flip undone
  }
  EXPECT_TRUE(L.mask[50 * kLimbs + 0] & kMaskJump);
  EXPECT_TRUE(L.mask[51 * kLimbs + 2] & kMaskJump);
  EXPECT_FALSE(L.mask[20 * kLimbs + 0] & kMaskJump);
  // a bent elbow on a single frame is enough to forbid the (pi, pi) branch trade of a clip
  Labels B = arm_labels(-2.1, 2.7, 5 * kDeg, -2.1, 2.7, 5 * kDeg);
  B.flexion[60 * 4 + 1] = 25 * kDeg;
  const auto b = repair_arm_branches(B, 120, {});
  EXPECT_NEAR(b[0].upper, kPi, 1e-12);
  EXPECT_EQ(b[1].upper, 0);
  EXPECT_TRUE(b[1].bent);
}

namespace {

// The toy body as a sequence with a thumb on the left hand (offset in the wrist frame).
SequenceOptions toy_sequence_options() {
  SequenceOptions o;
  o.set = parse_keypoint_set("toy_kp.json", R"({"name": "toy_kp", "keypoints": [
      {"name": "HipL", "landmark": "hip_l"}, {"name": "HipR", "landmark": "hip_r"},
      {"name": "ShoulderL", "landmark": "shoulder_l"}, {"name": "ElbowL", "landmark": "elbow_l"},
      {"name": "WristL", "landmark": "wrist_l"}, {"name": "ThumbL", "landmark": "thumb_l"},
      {"name": "ElbowR", "landmark": "elbow_r"}, {"name": "WristR", "landmark": "wrist_r"},
      {"name": "ThumbR", "landmark": "thumb_r"}],
    "frame": {"left": "HipL", "right": "HipR"}})");
  SkeletonMap m = toy_map();
  const SkeletonMap lm = parse_map("toy_lm.json", R"({"name": "toy", "landmarks": {
      "hip_l": {"joint": "lfem"}, "hip_r": {"joint": "rfem"}, "shoulder_l": {"joint": "lhum"},
      "elbow_l": {"joint": "lrad"}, "wrist_l": {"joint": "lwri"}, "thumb_l": {"joint": "lwri", "offset": [0.03, 0, 0.05]},
      "elbow_r": {"joint": "rrad"}, "wrist_r": {"joint": "rwri"}, "thumb_r": {"joint": "rwri", "offset": [-0.03, 0, 0.05]}},)" + kToyLimbs);
  o.map = lm;
  o.fps = 0;
  o.virtual_cameras.count = 0;
  o.store_motion = true;
  return o;
}

// Left elbow bent 90 deg forward, left wrist twisted by `wrist_l`; right arm straight with the
// humerus and wrist twisted by `hum_r` and `wrist_r` (the split a solver may choose).
SkeletalClip toy_arms(double wrist_l, double hum_r, double wrist_r) {
  SkeletalClip c = toy_body(60);
  const auto& sk = c.skeleton;
  for (int t = 0; t < 60; ++t) {
    const double w = 0.2 * std::sin(0.1 * t);
    c.motion.at(t, sk.find("lhum")) = aa(0.3 * w, Eigen::Vector3d::UnitX());
    c.motion.at(t, sk.find("lrad")) = aa(-kPi / 2, Eigen::Vector3d::UnitY());
    c.motion.at(t, sk.find("lwri")) = aa(wrist_l + w, Eigen::Vector3d::UnitX());
    c.motion.at(t, sk.find("rhum")) = aa(hum_r + w, -Eigen::Vector3d::UnitX());
    c.motion.at(t, sk.find("rwri")) = aa(wrist_r - w, -Eigen::Vector3d::UnitX());
  }
  return c;
}

}  // namespace

TEST(Twist, MakeSequenceTurnsAFlippedHandBackInTheMotionToo) {
  const SequenceOptions o = toy_sequence_options();
  SequenceMeta meta;
  meta.name = meta.source = "toy";
  // the same physical motion twice: once with the hand half a turn round the forearm (a solver
  // flip) and the right arm's twist split 180 / -180 deg between humerus and wrist, once clean
  const Sequence flipped = make_sequence(toy_arms(kPi - 0.4, kPi - 0.2, -kPi + 0.5), o, meta);
  const Sequence clean = make_sequence(toy_arms(-0.4, -0.2, 0.5), o, meta);
  ASSERT_EQ(flipped.frames, 60);
  EXPECT_TRUE(flipped.jumps.arms[0].hand_flip());
  EXPECT_FALSE(clean.jumps.arms[0].hand_flip());
  EXPECT_EQ(clean.jumps.arms[0].fore, 0);
  const int thumb_l = 5, thumb_r = 8;
  for (int t = 0; t < 60; ++t) {
    for (int l = 0; l < kLimbs; ++l)
      EXPECT_NEAR(wrap_angle(flipped.twist[t * kLimbs + l] - clean.twist[t * kLimbs + l]), 0, 1e-5) << t << " " << kLimbNames[l];
    EXPECT_NEAR(clean.twist[t * kLimbs + 2], -0.4 + 0.2 * std::sin(0.1 * t), 1e-5);  // no repair of a clean clip
    EXPECT_EQ(clean.twist_mask[t * kLimbs + 2] & kMaskRepaired, 0);
    EXPECT_TRUE(flipped.twist_mask[t * kLimbs + 2] & kMaskRepaired);
    EXPECT_TRUE(flipped.twist_mask[t * kLimbs + 1] & kMaskRepaired);
    // the left thumb moved back with the label (the motion was fixed); the right thumb never moved
    for (int k : {thumb_l, thumb_r})
      for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(flipped.keypoints3d[(size_t(t) * 9 + k) * 3 + a], clean.keypoints3d[(size_t(t) * 9 + k) * 3 + a], 1e-5) << t;
  }
  // the stored motion is the fixed one: its left wrist rotation equals the clean clip's
  const int lwri = flipped.skeleton.find("lwri");
  EXPECT_LT(flipped.motion.at(10, lwri).angularDistance(clean.motion.at(10, lwri)), 1e-6);
  // --no-repair keeps the source's branch
  SequenceOptions raw = o;
  raw.jumps.repair = false;
  const Sequence unrepaired = make_sequence(toy_arms(kPi - 0.4, kPi - 0.2, -kPi + 0.5), raw, meta);
  EXPECT_NEAR(std::abs(wrap_angle(unrepaired.twist[2] - clean.twist[2])), kPi, 1e-5);
}

// HDM05 across actors: the same motion (a class) gives the same arm total twist and a forearm
// twist in the anatomical range for every actor once the half-turn hand frames are repaired; before
// the repair bd's left hand in every hopBothLegs clip, dg's and mm's in two kicks, bk's right hand
// in three hops sat ~180 deg off the other actors.
TEST(Twist, Hdm05ArmLabelsAgreeAcrossActors) {
  STICKBOT_REQUIRE_SHARED(shared);
  const std::string S = shared + "/data/hdm05";
  SequenceOptions o;
  o.set = load_keypoint_set("stick24");
  o.map = load_map("acclaim");
  o.fps = 30;
  o.virtual_cameras.count = 0;
  o.store_motion = false;
  struct Case {
    const char* clip;
    int side;
    bool flipped_in_source;
  };
  // per motion class: clips of all four actors, each with the side that moves
  const std::vector<std::pair<const char*, std::vector<Case>>> classes = {
      {"hopBothLegs1hops (left)", {{"HDM_bd_hopBothLegs1hops_001_120", 0, true}, {"HDM_bd_hopBothLegs1hops_007_120", 0, true},
                                   {"HDM_bk_hopBothLegs1hops_013_120", 0, false}, {"HDM_dg_hopBothLegs1hops_022_120", 0, false},
                                   {"HDM_mm_hopBothLegs1hops_031_120", 0, false}}},
      {"hopBothLegs1hops (right)", {{"HDM_bd_hopBothLegs1hops_001_120", 1, false}, {"HDM_bk_hopBothLegs1hops_016_120", 1, true},
                                    {"HDM_bk_hopBothLegs1hops_013_120", 1, false}, {"HDM_dg_hopBothLegs1hops_022_120", 1, false},
                                    {"HDM_mm_hopBothLegs1hops_031_120", 1, false}}},
      {"kickLFront1Reps (left)", {{"HDM_bd_kickLFront1Reps_001_120", 0, false}, {"HDM_bk_kickLFront1Reps_007_120", 0, false},
                                  {"HDM_dg_kickLFront1Reps_013_120", 0, true}, {"HDM_dg_kickLFront1Reps_015_120", 0, false},
                                  {"HDM_mm_kickLFront1Reps_023_120", 0, true}, {"HDM_mm_kickLFront1Reps_022_120", 0, false}}}};
  std::map<std::string, AcclaimSkeleton> asfs;
  for (const auto& [name, cases] : classes) {
    std::vector<double> att(cases.size());
    double s = 0, c = 0;
    for (size_t i = 0; i < cases.size(); ++i) {
      const std::string stem = cases[i].clip, actor = stem.substr(4, 2);
      if (!asfs.count(actor)) asfs[actor] = read_asf(S + "/asf/HDM_" + actor + ".asf");
      const SkeletalClip clip = read_amc(S + "/amc/" + stem + ".amc", asfs[actor], 120);
      SequenceMeta meta;
      meta.name = meta.source = stem;
      const Sequence q = make_sequence(clip, o, meta);
      const int side = cases[i].side;
      EXPECT_EQ(q.jumps.arms[size_t(side)].hand_flip(), cases[i].flipped_in_source) << stem;
      double as = 0, ac = 0, fs = 0, fc = 0;
      int bent = 0;
      for (int t = 0; t < q.frames; ++t) {
        as += std::sin(q.arm_total_twist[t * 2 + side]);
        ac += std::cos(q.arm_total_twist[t * 2 + side]);
        if (q.flexion[t * 4 + side] >= 45 * kDeg) {
          fs += std::sin(q.twist[t * kLimbs + 2 + side]);
          fc += std::cos(q.twist[t * kLimbs + 2 + side]);
          ++bent;
        }
      }
      att[i] = std::atan2(as, ac);
      s += std::sin(att[i]);
      c += std::cos(att[i]);
      ASSERT_GT(bent, 5) << stem;
      EXPECT_LT(std::abs(std::atan2(fs, fc)), 90 * kDeg) << stem << ": forearm twist out of its anatomical range";
    }
    const double mean = std::atan2(s, c);
    for (size_t i = 0; i < cases.size(); ++i)
      EXPECT_LT(std::abs(wrap_angle(att[i] - mean)), 50 * kDeg)
          << name << " " << cases[i].clip << ": arm total twist " << att[i] / kDeg << " deg, class mean " << mean / kDeg;
  }
}

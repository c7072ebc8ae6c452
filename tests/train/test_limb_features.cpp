// Limb-frame features and the twist augmentation (train/limb_features.h): invariance, the turn
// of one limb moving only its own twist angles, the augmentation against a real twist of the
// skeleton (the labels' sign), and on HDM05 the labels following the features within degrees.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>

#include "data/amc.h"
#include "data/asf.h"
#include "data/build.h"
#include "data/fk.h"
#include "data/labels.h"
#include "data/rotation.h"
#include "tests/common/paths.h"
#include "tests/common/temp_dir.h"
#include "tests/train/fixture.h"
#include "train/limb_features.h"
#include "train/samples.h"

using namespace stickbot;
using Eigen::Vector3d;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180;

// A hand-made stick24 frame (metres, y up, x = the body's left, z forward) with both elbows and
// knees bent and the thumbs off the hand axis, not left/right symmetric.
std::vector<float> posed_frame(const data::KeypointSet& set) {
  const std::map<std::string, Vector3d> p = {
      {"SpineBase", {0, 1.0, 0}},          {"SpineMid", {0, 1.25, 0.01}},       {"SpineShoulder", {0, 1.5, 0}},
      {"HeadTop", {0, 1.75, 0.02}},        {"ShoulderLeft", {0.2, 1.45, 0}},    {"ElbowLeft", {0.25, 1.2, 0.05}},
      {"WristLeft", {0.27, 1.15, 0.3}},    {"HandLeft", {0.28, 1.15, 0.36}},    {"HandTipLeft", {0.29, 1.15, 0.42}},
      {"ThumbLeft", {0.3, 1.19, 0.34}},    {"ShoulderRight", {-0.2, 1.45, 0}},  {"ElbowRight", {-0.3, 1.25, -0.05}},
      {"WristRight", {-0.35, 1.3, 0.2}},   {"HandRight", {-0.37, 1.31, 0.26}},  {"HandTipRight", {-0.39, 1.32, 0.31}},
      {"ThumbRight", {-0.33, 1.35, 0.24}}, {"HipLeft", {0.1, 0.95, 0}},         {"KneeLeft", {0.12, 0.52, 0.12}},
      {"AnkleLeft", {0.12, 0.1, 0.0}},     {"FootLeft", {0.14, 0.05, 0.15}},    {"HipRight", {-0.1, 0.95, 0}},
      {"KneeRight", {-0.13, 0.53, 0.08}},  {"AnkleRight", {-0.15, 0.1, -0.05}}, {"FootRight", {-0.18, 0.04, 0.1}}};
  std::vector<float> f(size_t(set.size()) * 3, 0.f);
  for (const auto& [name, v] : p) {
    const int k = set.find(name);
    EXPECT_GE(k, 0) << name;
    for (int d = 0; d < 3; ++d) f[size_t(3 * k + d)] = float(v[d]);
  }
  return f;
}

std::vector<float> features(const train::LimbFeatureIndex& ix, const std::vector<float>& pos) {
  std::vector<float> out(train::kLimbFeatures, NAN);
  train::limb_features(ix, pos.data(), out.data());
  return out;
}

// The angle of a (cos, sin) feature pair at `at`.
double angle(const std::vector<float>& f, int at) { return std::atan2(f[size_t(at + 1)], f[size_t(at)]); }

// Feature offsets (train/limb_features.h): arm s at 16 s, leg s at 32 + 10 s.
constexpr int kUpperTwist = 6, kForeTwist = 8, kHandDir = 10, kTotalTwist = 14, kKneeTwist = 6, kFootTwist = 8;
int arm(int s) { return 16 * s; }
int leg(int s) { return 32 + 10 * s; }

}  // namespace

TEST(LimbFeatures, InvariantToRotationTranslationAndScale) {
  const data::KeypointSet set = data::load_keypoint_set("stick24");
  const train::LimbFeatureIndex ix = train::LimbFeatureIndex::from(set);
  const std::vector<float> pos = posed_frame(set);
  const std::vector<float> f0 = features(ix, pos);
  for (float v : f0) EXPECT_TRUE(std::isfinite(v));
  // every twist pair is at full strength here (unit length), so no feature faded out
  for (int s = 0; s < 2; ++s)
    for (int at : {arm(s) + kUpperTwist, arm(s) + kForeTwist, arm(s) + kTotalTwist, leg(s) + kKneeTwist, leg(s) + kFootTwist})
      EXPECT_NEAR(std::hypot(f0[size_t(at)], f0[size_t(at + 1)]), 1.0, 1e-5) << "pair at " << at;
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.7, Vector3d(0.3, 1, -0.2).normalized()) *
                             Eigen::AngleAxisd(-1.1, Vector3d::UnitX())).toRotationMatrix();
  std::vector<float> moved = pos;
  for (int k = 0; k < set.size(); ++k) {
    const Vector3d v(pos[3 * k], pos[3 * k + 1], pos[3 * k + 2]);
    const Vector3d w = 1.3 * (R * v) + Vector3d(0.4, -2, 5);
    for (int d = 0; d < 3; ++d) moved[size_t(3 * k + d)] = float(w[d]);
  }
  const std::vector<float> f1 = features(ix, moved);
  for (int i = 0; i < train::kLimbFeatures; ++i) EXPECT_NEAR(f1[size_t(i)], f0[size_t(i)], 2e-5) << "feature " << i;
  // a missing keypoint gives zeros, not NaN
  std::vector<float> gap = pos;
  gap[size_t(3 * set.find("ThumbLeft"))] = NAN;
  for (float v : features(ix, gap)) EXPECT_TRUE(std::isfinite(v));
}

TEST(LimbFeatures, TurningALimbMovesOnlyItsOwnTwistAngles) {
  const data::KeypointSet set = data::load_keypoint_set("stick24");
  const train::LimbFeatureIndex ix = train::LimbFeatureIndex::from(set);
  const std::vector<float> pos = posed_frame(set);
  const std::vector<float> f0 = features(ix, pos);
  const std::vector<train::TwistChain> chains = train::twist_chains(set, ix);
  ASSERT_EQ(chains.size(), 6u);
  const double turn = 0.7;
  for (const train::TwistChain& c : chains) {
    std::vector<float> p = pos;
    train::apply_twist(c, turn, p.data());
    const std::vector<float> f = features(ix, p);
    const int s = c.limb % 2;
    auto shift = [&](int at) { return data::wrap_angle(angle(f, at) - angle(f0, at)); };
    const std::string what = set.keypoints[size_t(c.to)].name;
    if (c.limb < 2) {  // upper arm: its twist and the arm total turn, the forearm's does not
      EXPECT_NEAR(shift(arm(s) + kUpperTwist), turn, 1e-5) << what;
      EXPECT_NEAR(shift(arm(s) + kTotalTwist), turn, 1e-5) << what;
      EXPECT_NEAR(shift(arm(s) + kForeTwist), 0, 1e-5) << what;
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(f[size_t(arm(s) + kHandDir + i)], f0[size_t(arm(s) + kHandDir + i)], 1e-5);
    } else if (c.limb < 4) {  // forearm: its own twist (the total only nearly: the elbow is bent)
      EXPECT_NEAR(shift(arm(s) + kForeTwist), turn, 1e-5) << what;
      EXPECT_NEAR(shift(arm(s) + kUpperTwist), 0, 1e-5) << what;
    } else {  // thigh: both of its angles
      EXPECT_NEAR(shift(leg(s) + kKneeTwist), turn, 1e-5) << what;
      EXPECT_NEAR(shift(leg(s) + kFootTwist), turn, 1e-5) << what;
    }
    // the other side never moves
    const int other = 1 - s;
    const int first = c.limb < 4 ? arm(other) : leg(other), count = c.limb < 4 ? 16 : 10;
    for (int i = first; i < first + count; ++i) EXPECT_NEAR(f[size_t(i)], f0[size_t(i)], 1e-6) << what << " feature " << i;
  }
}

// With a straight elbow only the arm total is defined: the upper-arm and forearm pairs fade to 0
// and the total pair turns with either limb.
TEST(LimbFeatures, StraightArmKeepsTheTotalTwist) {
  const data::KeypointSet set = data::load_keypoint_set("stick24");
  const train::LimbFeatureIndex ix = train::LimbFeatureIndex::from(set);
  std::vector<float> pos = posed_frame(set);
  auto put = [&](const char* name, double x, double y, double z) {
    const int k = set.find(name);
    pos[size_t(3 * k)] = float(x), pos[size_t(3 * k + 1)] = float(y), pos[size_t(3 * k + 2)] = float(z);
  };
  put("ElbowLeft", 0.45, 1.45, 0);
  put("WristLeft", 0.7, 1.45, 0);
  put("HandLeft", 0.79, 1.455, 0.005);
  put("HandTipLeft", 0.88, 1.46, 0.01);
  put("ThumbLeft", 0.75, 1.47, 0.05);
  const std::vector<float> f0 = features(ix, pos);
  for (int at : {kUpperTwist, kForeTwist}) EXPECT_EQ(std::hypot(f0[size_t(at)], f0[size_t(at + 1)]), 0.f) << at;
  EXPECT_NEAR(std::hypot(f0[kTotalTwist], f0[kTotalTwist + 1]), 1.0, 1e-5);
  for (const train::TwistChain& c : train::twist_chains(set, ix)) {
    if (c.limb != 0 && c.limb != 2) continue;
    std::vector<float> p = pos;
    train::apply_twist(c, -0.9, p.data());
    const std::vector<float> f = features(ix, p);
    EXPECT_NEAR(data::wrap_angle(angle(f, kTotalTwist) - angle(f0, kTotalTwist)), -0.9, 1e-5) << data::kLimbNames[size_t(c.limb)];
  }
}

// The augmentation against the real thing: turning a limb's segment in the motion about its own
// long axis (as a mocap solver would report it) moves the keypoints exactly as apply_twist does
// and adds the turn to that limb's twist label and to no other.
TEST(LimbFeatures, TwistAugmentationEqualsTurningTheSkeleton) {
  STICKBOT_REQUIRE_SHARED(shared);
  const std::string S = shared + "/data/hdm05";
  const data::AcclaimSkeleton asf = data::read_asf(S + "/asf/HDM_dg.asf");
  const data::SkeletalClip clip = data::read_amc(S + "/amc/HDM_dg_throwBasketball_007_120.amc", asf, 120);
  const data::KeypointSet set = data::load_keypoint_set("stick24");
  const data::SkeletonMap map = data::load_map("acclaim");
  const auto rules = data::resolve_keypoints(set, map, clip.skeleton);
  const data::LabelSetup setup = data::setup_labels(clip.skeleton, map);
  const train::LimbFeatureIndex ix = train::LimbFeatureIndex::from(set);
  const std::vector<train::TwistChain> chains = train::twist_chains(set, ix);
  auto run = [&](const data::Motion& m, std::vector<Eigen::Vector3d>& kp, data::Labels& L) {
    const data::Poses poses = data::forward_kinematics(clip.skeleton, m);
    data::keypoints_from_poses(poses, rules, kp);
    data::compute_labels(setup, poses, data::TwistMethod::SwingTwist, L);
  };
  std::vector<Eigen::Vector3d> kp0;
  data::Labels L0;
  run(clip.motion, kp0, L0);
  const int K = set.size();
  const double turn = 0.6;
  for (const train::TwistChain& c : chains) {
    data::Motion m = clip.motion;
    const int seg = setup.limbs[size_t(c.limb)].segment;
    const Eigen::Quaterniond q(Eigen::AngleAxisd(turn, setup.axis_local[size_t(c.limb)]));
    for (int t = 0; t < m.frames; ++t) m.at(t, seg) = (m.at(t, seg) * q).normalized();
    std::vector<Eigen::Vector3d> kp;
    data::Labels L;
    run(m, kp, L);
    double worst = 0;
    for (int t = 0; t < m.frames; t += 7) {
      std::vector<float> p(size_t(K) * 3);
      for (int k = 0; k < K; ++k)
        for (int d = 0; d < 3; ++d) p[size_t(3 * k + d)] = float(kp0[size_t(t * K + k)][d]);
      train::apply_twist(c, turn, p.data());
      for (int k = 0; k < K; ++k)
        for (int d = 0; d < 3; ++d) worst = std::max(worst, std::abs(p[size_t(3 * k + d)] - kp[size_t(t * K + k)][d]));
      for (int l = 0; l < data::kLimbs; ++l) {
        const double expect = l == c.limb ? turn : 0.0;
        EXPECT_NEAR(data::wrap_angle(L.twist[size_t(t) * data::kLimbs + l] - L0.twist[size_t(t) * data::kLimbs + l] - expect), 0,
                    1e-6)
            << data::kLimbNames[size_t(l)] << " when turning " << data::kLimbNames[size_t(c.limb)] << ", frame " << t;
      }
    }
    // 0.3 mm: HDM05's wrist bone is 0.04 deg off the radius, so a wrist twist turns the hand about
    // a line that far from the elbow -> wrist line; everything else agrees to float precision
    EXPECT_LT(worst, c.limb == 2 || c.limb == 3 ? 5e-4 : 1e-5) << "keypoints after turning " << data::kLimbNames[size_t(c.limb)];
  }
}

// On HDM05 the labels are fixed by the joint positions wherever the elbow or knee is bent: the
// label minus the feature's angle is one constant across all four actors (the repaired labels;
// a label half a turn off, as the old jump repair left in mm throwBasketball_010, shows here).
TEST(LimbFeatures, Hdm05TwistLabelsFollowTheFeaturesAcrossActors) {
  STICKBOT_REQUIRE_SHARED(shared);
  test::TempDir d;
  data::BuildOptions bo;
  bo.sequence.set = data::load_keypoint_set("stick24");
  bo.sequence.map = data::load_map("acclaim");
  bo.sequence.fps = 30;
  bo.sequence.virtual_cameras.count = 0;
  bo.progress = false;
  data::build_dataset({shared + "/data/hdm05/amc"}, d.file("hdm05.h5"), bo);
  const train::RunConfig cfg = train::parse_run_config(
      {{"task", "rot"}, {"inputs", {{"limb_frames", true}}}, {"mask", {{"singular", true}}},
       {"network", {{"type", "sequential"}, {"layers", {{{"type", "linear"}, {"out", "auto"}}}}}}},
      "test");
  const train::SampleSet s = train::load_samples({d.file("hdm05.h5")}, {}, cfg);
  // (limb, feature pair, flexion row): upper arms and forearms by the elbow, thighs by the knee
  const std::vector<std::tuple<int, int, int>> checks = {{0, arm(0) + kUpperTwist, 0}, {1, arm(1) + kUpperTwist, 1},
                                                         {2, arm(0) + kForeTwist, 0},  {3, arm(1) + kForeTwist, 1},
                                                         {4, leg(0) + kKneeTwist, 2},  {5, leg(1) + kKneeTwist, 3}};
  std::vector<float> f(train::kLimbFeatures);
  for (const auto& [limb, at, flex] : checks) {
    // residual per actor: circular mean (the offset) and RMS about it
    std::map<std::string, std::vector<double>> res;
    for (const int64_t g : s.samples) {
      if (s.W(limb, g) <= 0 || s.flexion(flex, g) < 30 * kDeg) continue;
      train::limb_features(s.limb_index, s.P.col(g).data(), f.data());
      res[s.seqs[size_t(s.frame_seq[size_t(g)])].subject].push_back(
          data::wrap_angle(s.twist(limb, g) - std::atan2(f[size_t(at + 1)], f[size_t(at)])));
    }
    ASSERT_EQ(res.size(), 4u) << data::kLimbNames[size_t(limb)];
    std::vector<double> offsets;
    for (const auto& [actor, r] : res) {
      double sn = 0, cs = 0;
      for (double x : r) sn += std::sin(x), cs += std::cos(x);
      const double off = std::atan2(sn, cs);
      double sq = 0;
      for (double x : r) sq += std::pow(data::wrap_angle(x - off), 2);
      const double rms = std::sqrt(sq / double(r.size()));
      std::printf("%-10s %s: %5zu frames, label - feature %7.1f deg, RMS about it %4.1f deg\n",
                  data::kLimbNames[size_t(limb)], actor.c_str(), r.size(), off / kDeg, rms / kDeg);
      // thighs less tightly: the pelvis frame comes from three points 10 cm apart
      EXPECT_LT(rms, (limb < 4 ? 9 : 14) * kDeg) << data::kLimbNames[size_t(limb)] << " " << actor;
      offsets.push_back(off);
    }
    for (double o : offsets)
      EXPECT_LT(std::abs(data::wrap_angle(o - offsets[0])), 16 * kDeg) << data::kLimbNames[size_t(limb)] << ": actors disagree";
  }
}

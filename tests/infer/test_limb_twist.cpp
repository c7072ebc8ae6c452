// Limb roll from twist angles (infer/retarget/limb_twist.h): the rebuilt reference perpendicular
// on synthetic limbs, and, on a real HDM05 clip, the whole path a rotation model's predictions
// take — twist labels computed by the data layer -> HumanMotion::twists -> limb_twist rebuild in
// the scaler -> retarget — giving the G1 the forearm / upper-arm roll that the thumb keypoints
// give it.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "data/amc.h"
#include "data/asf.h"
#include "data/fk.h"
#include "data/keypoint_set.h"
#include "data/labels.h"
#include "infer/kinematics/forward_kinematics.h"
#include "infer/retarget/human_from_clip.h"
#include "infer/retarget/limb_twist.h"
#include "infer/retarget/retargeter.h"
#include "infer/robot/robot_library.h"
#include "tests/common/paths.h"

using namespace stickbot::infer;
namespace data = stickbot::data;

namespace {

double angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

Eigen::Matrix3d rot(double a, const Eigen::Vector3d& axis) { return Eigen::AngleAxisd(a, axis.normalized()).toRotationMatrix(); }

}  // namespace

TEST(LimbTwist, NamesFollowTheDataLayersLimbs) {
  for (int l = 0; l < data::kLimbs; ++l) {
    const std::string ours = twist_name_from_label(data::kLimbNames[size_t(l)]);
    EXPECT_EQ(ours, kTwistLimbNames[size_t(l)]) << data::kLimbNames[size_t(l)];
    EXPECT_EQ(find_twist_limb(ours), l);
  }
  EXPECT_EQ(find_twist_limb("l_palm"), -1);
}

TEST(LimbTwist, RestPoseTwistTurnsTheReferenceAboutTheLimb) {
  // left arm at rest (along +y, palm down): the reference is forward (+x, the thumb side); a
  // twist theta turns it by theta about the limb's direction
  for (double th : {0.0, 0.4, -1.2, 2.9}) {
    const Eigen::Vector3d r = limb_reference(limb_frame(Eigen::Matrix3d::Identity(), Eigen::Vector3d::UnitY(),
                                                        Eigen::Vector3d::UnitY() * 0.3, th));
    EXPECT_LT((r - rot(th, Eigen::Vector3d::UnitY()) * Eigen::Vector3d::UnitX()).norm(), 1e-12) << th;
  }
  // any parent rotation, direction and twist: unit, perpendicular to the limb; a rotation of
  // the whole chain (parent and direction) rotates the reference with it
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 1);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix3d P = rot(n(rng), Eigen::Vector3d(n(rng), n(rng), n(rng)));
    const Eigen::Matrix3d Q = rot(n(rng), Eigen::Vector3d(n(rng), n(rng), n(rng)));
    const Eigen::Vector3d u(n(rng), n(rng), n(rng));
    const double th = n(rng);
    const Eigen::Vector3d r = limb_reference(limb_frame(P, -Eigen::Vector3d::UnitZ(), u, th));
    EXPECT_NEAR(r.norm(), 1.0, 1e-12);
    EXPECT_NEAR(r.dot(u.normalized()), 0.0, 1e-12);
    const Eigen::Vector3d rq = limb_reference(limb_frame(Q * P, -Eigen::Vector3d::UnitZ(), Q * u, th));
    EXPECT_LT((rq - Q * r).norm(), 1e-9);
  }
}

TEST(LimbTwist, ResamplingTakesTheShorterWayRound) {
  HumanMotion h;
  h.fps = 2;
  h.frames = 2;
  h.names = {"pelvis"};
  h.positions = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  h.twist_names = {"l_forearm"};
  h.twists = {3.0, -3.0};  // 0.28 rad apart across +-pi, not 6 rad through 0
  const HumanMotion r = h.resampled(4);
  ASSERT_EQ(r.frames, 3);
  EXPECT_NEAR(std::abs(r.twist(1, 0)), M_PI, 1e-12);
}

// NOT MET YET, so disabled (run with --gtest_also_run_disabled_tests): on HDM_bd_throwBasketball_001
// the palm axis from the twist labels is off the thumb-driven one by a near-constant roll
// (measured: left -58..-88 deg, mean 72; right 57..64 deg, mean 60; upper arm 111 / 14 deg), i.e.
// the HDM05 skeleton's rest hand is not palms-down-thumbs-forward as limb_twist.h assumes: the
// rest reference needs the source skeleton's rest thumb direction (not carried by HumanMotion yet).
//
// The G1's forearm roll is carried by the palm axis (left/right_wrist_yaw_link z, what the map's
// l_palm / r_palm directions drive) and its upper-arm roll by the elbow axis
// (left/right_elbow_link y, the hinge, perpendicular to the upper arm).
TEST(LimbTwistShared, DISABLED_Hdm05LabelsRebuildTheThumbRollOnTheG1) {
  STICKBOT_REQUIRE_SHARED(shared);
  const std::string S = shared + "/data/hdm05";
  const data::AcclaimSkeleton asf = data::read_asf(S + "/asf/HDM_bd.asf");
  const data::SkeletalClip clip = data::read_amc(S + "/amc/HDM_bd_throwBasketball_001_120.amc", asf, 120);

  // the data layer's labels, as `stickbot data build` stores them and a rotation model learns them
  const data::SkeletonMap smap = data::load_map("acclaim");
  const data::LabelSetup setup = data::setup_labels(clip.skeleton, smap);
  const data::Poses poses = data::forward_kinematics(clip.skeleton, clip.motion);
  data::Labels labels;
  data::compute_labels(setup, poses, data::TwistMethod::SwingTwist, labels);
  ASSERT_EQ(labels.frames, clip.motion.frames);

  const HumanMotion with_thumbs = human_motion_from_clip(clip);
  ASSERT_GE(with_thumbs.find("l_thumb"), 0);
  // the same clip as a stick figure without thumbs: the roll is invisible in its keypoints
  HumanMotion bare;
  bare.source = with_thumbs.source + " (no thumbs)";
  bare.fps = with_thumbs.fps;
  bare.frames = with_thumbs.frames;
  std::vector<int> keep;
  for (int k = 0; k < with_thumbs.num_keypoints(); ++k)
    if (with_thumbs.names[size_t(k)] != "l_thumb" && with_thumbs.names[size_t(k)] != "r_thumb")
      keep.push_back(k), bare.names.push_back(with_thumbs.names[size_t(k)]);
  for (int t = 0; t < bare.frames; ++t)
    for (int k : keep) bare.positions.push_back(with_thumbs.at(t, k));
  HumanMotion twisted = bare;
  twisted.source = with_thumbs.source + " (no thumbs, twist labels)";
  for (int l = 0; l < data::kLimbs; ++l) twisted.twist_names.push_back(twist_name_from_label(data::kLimbNames[size_t(l)]));
  twisted.twists.assign(labels.twist.begin(), labels.twist.end());

  const RobotModel m = load_robot("g1", true);
  RetargetMap map = load_map_file(stickbot::test::fixture("../../models/retarget/g1_29dof.map.json"));
  map.bind(m);
  const RetargetResult a = retarget_sequence(m, map, with_thumbs, RetargetOptions{});
  const RetargetResult b = retarget_sequence(m, map, twisted, RetargetOptions{});
  const RetargetResult c = retarget_sequence(m, map, bare, RetargetOptions{});
  ASSERT_EQ(a.trajectory.frames(), b.trajectory.frames());
  ASSERT_EQ(a.trajectory.frames(), c.trajectory.frames());

  struct Axis {
    const char* link;
    Eigen::Vector3d local;
    double sum_b = 0, sum_c = 0;
    std::vector<double> roll;  // signed angle a -> b about the link's x (diagnostic)
  };
  std::vector<Axis> axes = {{"left_wrist_yaw_link", Eigen::Vector3d::UnitZ(), 0, 0, {}},
                            {"right_wrist_yaw_link", Eigen::Vector3d::UnitZ(), 0, 0, {}},
                            {"left_elbow_link", Eigen::Vector3d::UnitY(), 0, 0, {}},
                            {"right_elbow_link", Eigen::Vector3d::UnitY(), 0, 0, {}}};
  RobotData da(m), db(m), dc(m);
  const int T = a.trajectory.frames();
  for (int t = 0; t < T; ++t) {
    forward_kinematics(m, da, a.trajectory.base[t], a.trajectory.q.col(t));
    forward_kinematics(m, db, b.trajectory.base[t], b.trajectory.q.col(t));
    forward_kinematics(m, dc, c.trajectory.base[t], c.trajectory.q.col(t));
    for (Axis& x : axes) {
      const int link = m.link_index(x.link);
      ASSERT_GE(link, 0) << x.link;
      const Eigen::Vector3d va = da.link_pose[link].R * x.local;
      const Eigen::Vector3d vb = db.link_pose[link].R * x.local, ax = da.link_pose[link].R.col(0);
      x.sum_b += angle(va, vb);
      x.roll.push_back(std::atan2(ax.dot(va.cross(vb)), va.dot(vb)));
      x.sum_c += angle(va, dc.link_pose[link].R * x.local);
    }
  }
  for (const Axis& x : axes) {
    const double mean_b = x.sum_b / T, mean_c = x.sum_c / T;
    std::printf("%-22s roll a->b every 8th frame:", x.link);
    for (size_t i = 0; i < x.roll.size(); i += 8) std::printf(" %.0f", x.roll[i] * 180 / M_PI);
    std::printf("\n");
    std::printf("%-22s mean angle to the thumb-driven axis: twist labels %.1f deg, neither %.1f deg\n", x.link,
                mean_b * 180 / M_PI, mean_c * 180 / M_PI);
    const bool palm = std::string(x.link).find("wrist") != std::string::npos;
    EXPECT_LT(mean_b, (palm ? 20.0 : 10.0) * M_PI / 180) << x.link;
    if (palm) {
      EXPECT_LT(mean_b, 0.5 * mean_c) << x.link << ": the labels must recover what the thumbs show";
    }
  }
}

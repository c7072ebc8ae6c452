// Limb roll from twist angles (infer/retarget/limb_twist.h): the rebuilt reference perpendicular
// on synthetic limbs, and, on a real HDM05 clip, the whole path a rotation model's predictions
// take — twist labels computed by the data layer -> HumanMotion::twists -> limb_twist rebuild in
// the scaler -> retarget — giving the G1 the forearm roll of the source skeleton.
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

// The whole path a rotation model's predictions take, on a real HDM05 clip: twist labels from
// the data layer -> HumanMotion::twists -> limb_twist rebuild in the scaler -> retarget. The
// truth is the source skeleton's own forearm: the wrist bone's rotation since rest (Acclaim
// keeps the forearm's roll, pronation, in the lwrist bone's ry) turning the rest pose's forward
// axis — the thumb side, as HDM05's rest hand is palms down, thumbs forward.
//
// Not the thumb keypoints: HDM05's hands are flexed at the wrist by up to ~40 degrees, so the
// thumb, off to the side of the hand, shows the forearm's roll plus wrist flexion (off the
// forearm bone by 34-93 degrees mean on this clip). The G1 carries the forearm roll in
// left/right_wrist_roll_link (its z axis is the thumb side with the wrist pitch/yaw at zero);
// its hand after wrist pitch and yaw follows the thumbs when there are thumbs.
TEST(LimbTwistShared, Hdm05LabelsGiveTheG1ItsForearmRoll) {
  STICKBOT_REQUIRE_SHARED(shared);
  const std::string S = shared + "/data/hdm05";
  const data::AcclaimSkeleton asf = data::read_asf(S + "/asf/HDM_bd.asf");
  const data::SkeletalClip clip = data::read_amc(S + "/amc/HDM_bd_throwBasketball_001_120.amc", asf, 120);

  // the data layer's labels, as `stickbot data build` stores them and a rotation model learns them
  const data::SkeletonMap smap = data::load_map("acclaim");
  const data::LabelSetup setup = data::setup_labels(clip.skeleton, smap);
  const data::Poses poses = data::forward_kinematics(clip.skeleton, clip.motion);
  const data::Poses rest = data::rest_pose(clip.skeleton);
  data::Labels labels;
  data::compute_labels(setup, poses, data::TwistMethod::SwingTwist, labels);
  ASSERT_EQ(labels.frames, clip.motion.frames);

  // the clip as a stick figure without thumbs (the roll is invisible in its keypoints), with and
  // without the twist labels
  const HumanMotion full = human_motion_from_clip(clip);
  HumanMotion bare;
  bare.source = full.source + " (no thumbs)";
  bare.fps = full.fps;
  bare.frames = full.frames;
  std::vector<int> keep;
  for (int k = 0; k < full.num_keypoints(); ++k)
    if (full.names[size_t(k)] != "l_thumb" && full.names[size_t(k)] != "r_thumb")
      keep.push_back(k), bare.names.push_back(full.names[size_t(k)]);
  for (int t = 0; t < bare.frames; ++t)
    for (int k : keep) bare.positions.push_back(full.at(t, k));
  HumanMotion twisted = bare;
  twisted.source = full.source + " (no thumbs, twist labels)";
  for (int l = 0; l < data::kLimbs; ++l) twisted.twist_names.push_back(twist_name_from_label(data::kLimbNames[size_t(l)]));
  twisted.twists.assign(labels.twist.begin(), labels.twist.end());

  const RobotModel m = load_robot("g1", true);
  RetargetMap map = load_map_file(stickbot::test::fixture("../../models/retarget/g1_29dof.map.json"));
  map.bind(m);
  RetargetOptions opt;
  opt.fps = clip.motion.fps;  // frame t of the trajectory is frame t of the clip
  const RetargetResult b = retarget_sequence(m, map, twisted, opt);
  const RetargetResult c = retarget_sequence(m, map, bare, opt);
  const int T = b.trajectory.frames();
  ASSERT_EQ(T, clip.motion.frames);
  ASSERT_EQ(c.trajectory.frames(), T);

  // the scaler turns the human about z to face the robot's +x at the calibration frame
  const Eigen::Vector3d left = full.at(0, full.find("l_hip")) - full.at(0, full.find("r_hip"));
  const Eigen::Matrix3d align = rot(M_PI / 2 - std::atan2(left.y(), left.x()), Eigen::Vector3d::UnitZ());
  Eigen::Matrix3d z_up;  // the Acclaim world (y up, z forward) -> ours (z up, x forward)
  z_up << 0, 0, 1, 1, 0, 0, 0, 1, 0;

  RobotData db(m), dc(m);
  for (int side = 0; side < 2; ++side) {
    const int wrist = clip.skeleton.require(side ? "rwrist" : "lwrist", "test");
    const int link = m.link_index(side ? "right_wrist_roll_link" : "left_wrist_roll_link");
    ASSERT_GE(link, 0);
    double sum_b = 0, sum_c = 0;
    for (int t = 0; t < T; ++t) {
      forward_kinematics(m, db, b.trajectory.base[t], b.trajectory.q.col(t));
      forward_kinematics(m, dc, c.trajectory.base[t], c.trajectory.q.col(t));
      const Eigen::Matrix3d since_rest = poses.rot(t, wrist) * rest.rot(0, wrist).transpose();
      const Eigen::Vector3d truth = align * z_up * since_rest * z_up.transpose() * Eigen::Vector3d::UnitX();
      // compare about the robot's forearm (its roll axis), where the roll lives
      auto roll_error = [&](const RobotData& d) {
        const Eigen::Vector3d axis = d.link_pose[link].R.col(0);
        const Eigen::Vector3d want = truth - truth.dot(axis) * axis;
        return angle(want, d.link_pose[link].R.col(2));
      };
      sum_b += roll_error(db);
      sum_c += roll_error(dc);
    }
    const double mean_b = sum_b / T * 180 / M_PI, mean_c = sum_c / T * 180 / M_PI;
    std::printf("%s forearm roll off the skeleton's: twist labels %.1f deg, neither %.1f deg\n", side ? "right" : "left",
                mean_b, mean_c);
    EXPECT_LT(mean_b, 15.0) << (side ? "right" : "left");
    EXPECT_LT(mean_b, 0.5 * mean_c) << (side ? "right" : "left") << ": the labels must give what the keypoints cannot";
  }
}

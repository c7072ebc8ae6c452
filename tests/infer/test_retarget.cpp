// Retargeting: maps, scaling, self-consistency (human keypoints made by the robot's own FK),
// limits/velocity safety, offline smoothing, auto-map, trajectory files, bad input.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "infer/ik/offline_solver.h"
#include "infer/kinematics/forward_kinematics.h"
#include "infer/retarget/auto_map.h"
#include "infer/retarget/human_motion_io.h"
#include "infer/retarget/metrics.h"
#include "infer/retarget/retargeter.h"
#include "infer/retarget/trajectory_io.h"
#include "infer/robot/configuration_csv.h"
#include "infer/robot/robot_library.h"
#include "infer/robot/urdf_loader.h"
#include "tests/common/alloc_counter.h"
#include "tests/common/paths.h"
#include "tests/infer/test_robots.h"

using namespace stickbot::infer;

namespace {

std::string g1_map_path() { return stickbot::test::fixture("../../models/retarget/g1_29dof.map.json"); }

// The G1: the authored model in models/robots (always there).
RobotModel g1(bool floating) { return load_robot("g1", floating); }

// A "human" whose keypoints are the robot's own mapped points for a smooth joint motion: the
// retargeter must give them back (scale factors 1, targets reachable).
HumanMotion human_from_robot(const RobotModel& m, const RetargetMap& map, int frames, double amplitude,
                             std::vector<Eigen::VectorXd>* truth = nullptr) {
  HumanMotion h;
  h.source = "synthetic";
  h.fps = 30;
  h.frames = frames;
  h.names.push_back(map.root_human);
  for (const auto& p : map.positions) h.names.push_back(p.human);
  RobotData d(m);
  const Eigen::VectorXd rest = map_rest_configuration(m, map);
  for (int t = 0; t < frames; ++t) {
    Eigen::VectorXd q = rest;
    for (int i = 0; i < m.nq(); ++i) {
      const Joint& j = m.joints[i];
      q[i] += amplitude * std::sin(0.07 * t * (1 + i % 3) + i) * (t > 0);
      if (j.bounded) q[i] = std::clamp(q[i], j.lower + 0.05, j.upper - 0.05);
    }
    if (truth) truth->push_back(q);
    Pose base;
    forward_kinematics(m, d, Pose{}, rest);
    double zmin = 1e9;
    for (const auto& c : map.contacts)
      for (const auto& s : c.sole) zmin = std::min(zmin, d.link_pose[c.link_index].act(s).z());
    base.p.z() = map.contacts.empty() ? 0.0 : -zmin;
    forward_kinematics(m, d, base, q);
    h.positions.push_back(d.link_pose[map.root_link_index].act(map.root_offset));
    for (const auto& p : map.positions) h.positions.push_back(d.link_pose[p.link_index].act(p.offset));
  }
  return h;
}

RetargetMap g1_map(const RobotModel& m) {
  RetargetMap map = load_map_file(g1_map_path());
  map.bind(m);
  return map;
}

}  // namespace

TEST(RetargetMap, ParsesAndBindsTheG1Map) {
  const RobotModel m = g1(true);
  const RetargetMap map = g1_map(m);
  EXPECT_EQ(map.scaling, Scaling::PerLimb);
  EXPECT_GE(map.positions.size(), 15u);
  EXPECT_EQ(map.contacts.size(), 4u);  // heel and toe parts of each foot
  EXPECT_TRUE(map.balance);
}

TEST(RetargetMap, UnknownLinkAndBadShapesGiveClearErrors) {
  const RobotModel m = g1(true);
  nlohmann::json j = load_map_file(g1_map_path()).to_json();
  j["positions"][3]["link"] = "no_such_link";
  RetargetMap bad = parse_map(j, "bad.map.json");
  try {
    bad.bind(m);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bad.map.json: positions[3].link: 'no_such_link' is not a link"), std::string::npos)
        << e.what();
  }
  nlohmann::json k = j;
  k["directions"][0]["axis"] = {1, 2};
  EXPECT_THROW(parse_map(k, "x.json"), std::invalid_argument);
  nlohmann::json l = j;
  l.erase("root");
  EXPECT_THROW(parse_map(l, "x.json"), std::invalid_argument);
  nlohmann::json s = j;
  s["scaling"] = "stretch";
  EXPECT_THROW(parse_map(s, "x.json"), std::invalid_argument);
  nlohmann::json v = j;
  v["ik"]["base_speed"] = -1;
  EXPECT_THROW(parse_map(v, "x.json"), std::invalid_argument);
  v["ik"]["base_speed"] = 2.0;  // and it round-trips through to_json
  v["ik"]["base_turn_rate"] = 4.0;
  const RetargetMap rt = parse_map(parse_map(v, "x.json").to_json(), "y.json");
  EXPECT_EQ(rt.base_speed, 2.0);
  EXPECT_EQ(rt.base_turn_rate, 4.0);
}

TEST(HumanMotion, NonFiniteFramesAreRejectedByName) {
  HumanMotion h;
  h.fps = 30;
  h.frames = 2;
  h.names = {"pelvis", "l_wrist"};
  h.positions = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), Eigen::Vector3d::Zero(),
                 Eigen::Vector3d(NAN, 0, 0)};
  try {
    h.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("frame 1 keypoint 'l_wrist'"), std::string::npos) << e.what();
  }
}

TEST(Retarget, G1RecoversItsOwnMotion) {
  const RobotModel m = g1(true);
  // positions only (directions, contacts and balance would trade tracking for other goals)
  RetargetMap map = g1_map(m);
  map.directions.clear();
  map.contacts.clear();
  map.balance = false;
  const HumanMotion h = human_from_robot(m, map, 60, 0.3);
  const RetargetResult r = retarget_sequence(m, map, h, RetargetOptions{});
  Retargeter layout(m, map, h.names, h.twist_names, 30);
  const nlohmann::json mt = compute_metrics(m, layout.tasks(), r.record, r.trajectory, r.seconds);
  EXPECT_LT(mt["keypoint_err_m_mean"].get<double>(), 0.005) << mt.dump(1);
  EXPECT_EQ(mt["limit_violations"].get<long>(), 0);
  EXPECT_EQ(mt["velocity_violations"].get<long>(), 0);
}

TEST(Retarget, G1FullMapStaysCloseOnItsOwnMotion) {
  const RobotModel m = g1(true);
  const RetargetMap map = g1_map(m);
  const HumanMotion h = human_from_robot(m, map, 60, 0.15);
  const RetargetResult r = retarget_sequence(m, map, h, RetargetOptions{});
  Retargeter layout(m, map, h.names, h.twist_names, 30);
  const nlohmann::json mt = compute_metrics(m, layout.tasks(), r.record, r.trajectory, r.seconds);
  // the synthetic legs move without regard to the floor, so held contacts and balance cost tracking
  EXPECT_LT(mt["keypoint_err_m_mean"].get<double>(), 0.03) << mt.dump(1);
  EXPECT_EQ(mt["limit_violations"].get<long>(), 0);
  EXPECT_EQ(mt["velocity_violations"].get<long>(), 0);
}

TEST(Retarget, PerLimbScalingMakesALargerHumanReachable) {
  const RobotModel m = g1(true);
  RetargetMap map = g1_map(m);
  map.directions.clear();  // scaling concerns positions
  map.contacts.clear();
  map.balance = false;
  HumanMotion h = human_from_robot(m, map, 40, 0.25);
  // a 1.4x larger human with longer forearms: per-limb scaling must undo both
  const int lw = h.find("l_wrist"), le = h.find("l_elbow"), lh = h.find("l_hand");
  for (int t = 0; t < h.frames; ++t) {
    const Eigen::Vector3d fore = h.at(t, lw) - h.at(t, le);
    h.at(t, lw) += 0.3 * fore;
    h.at(t, lh) += 0.3 * fore;
    for (int k = 0; k < h.num_keypoints(); ++k) h.at(t, k) = 1.4 * h.at(t, k) + Eigen::Vector3d(2, -1, 0);
  }
  for (Scaling s : {Scaling::PerLimb, Scaling::None}) {
    RetargetMap mm = map;
    mm.scaling = s;
    const RetargetResult r = retarget_sequence(m, mm, h, RetargetOptions{});
    Retargeter layout(m, mm, h.names, h.twist_names, 30);
    const nlohmann::json mt = compute_metrics(m, layout.tasks(), r.record, r.trajectory, r.seconds);
    if (s == Scaling::PerLimb) EXPECT_LT(mt["keypoint_err_m_mean"].get<double>(), 0.015) << mt.dump(1);
    else EXPECT_GT(mt["keypoint_err_m_mean"].get<double>(), 0.05) << "unscaled targets should not be reachable";
    EXPECT_EQ(mt["limit_violations"].get<long>(), 0);
    EXPECT_EQ(mt["velocity_violations"].get<long>(), 0);
  }
}

// Keypoint noise: the offline solve smooths it out. Its tracking error is scored against the
// noise-free keypoints (the per-frame solve follows the noise, so against the noisy targets any
// smoothing looks worse): offline must be smoother and no further from the truth. Frame 0 (the
// calibration frame) is clean, so the clean run's targets are the truth of the noisy runs.
TEST(Retarget, OfflineSmoothsNoisyInputAtSimilarError) {
  const RobotModel m = g1(true);
  RetargetMap map = g1_map(m);
  // the synthetic legs move without regard to the floor: held contacts would measure the
  // contact handling, not the smoothing
  map.contacts.clear();
  map.balance = false;
  const HumanMotion clean = human_from_robot(m, map, 90, 0.25);
  HumanMotion h = clean;
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0, 0.01);
  for (size_t i = h.names.size(); i < h.positions.size(); ++i) h.positions[i] += Eigen::Vector3d(n(rng), n(rng), n(rng));
  RetargetOptions o;
  const RetargetResult truth = retarget_sequence(m, map, clean, o);
  const RetargetResult a = retarget_sequence(m, map, h, o);
  o.offline = true;
  const RetargetResult b = retarget_sequence(m, map, h, o);
  Retargeter layout(m, map, h.names, h.twist_names, 30);
  const auto ma = compute_metrics(m, layout.tasks(), truth.record, a.trajectory, a.seconds);
  const auto mb = compute_metrics(m, layout.tasks(), truth.record, b.trajectory, b.seconds);
  const auto noisy = compute_metrics(m, layout.tasks(), a.record, a.trajectory, a.seconds);
  EXPECT_LT(mb["jerk_mean"].get<double>(), 0.5 * ma["jerk_mean"].get<double>()) << ma.dump() << "\n" << mb.dump();
  EXPECT_LT(mb["keypoint_err_m_mean"].get<double>(), ma["keypoint_err_m_mean"].get<double>()) << ma.dump() << "\n" << mb.dump();
  // the noise is what the per-frame solve tracks: it is further from the truth than from its targets
  EXPECT_GT(ma["keypoint_err_m_mean"].get<double>(), noisy["keypoint_err_m_mean"].get<double>());
  EXPECT_EQ(mb["limit_violations"].get<long>(), 0);
  EXPECT_EQ(mb["velocity_violations"].get<long>(), 0);
}

// The generic band assembly of the offline smoothness terms against the dense Hessian and
// gradient of the same cost, by central differences (exact for a quadratic), on a tiny
// sequence: entries w c_i c_j at (s+i, s+j), right-hand side -(1/2) gradient, nothing outside
// the band, and the velocity / acceleration / jerk operators together.
TEST(OfflineSolver, SmoothnessBandMatchesDenseFiniteDifferenceHessian) {
  const int T = 7, nv = 2;
  const std::vector<DifferenceOperator> ops = {{0.3, {-1, 1}}, {0.7, {1, -2, 1}}, {1.9, {-1, 3, -3, 1}}};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::VectorXd x(T * nv);
  for (int i = 0; i < x.size(); ++i) x[i] = u(rng);
  auto cost = [&](const Eigen::VectorXd& y) {
    double c = 0;
    for (const auto& op : ops)
      for (int s = 0; s + int(op.c.size()) <= T; ++s) {
        Eigen::VectorXd r = Eigen::VectorXd::Zero(nv);
        for (size_t j = 0; j < op.c.size(); ++j) r += op.c[j] * y.segment((s + j) * nv, nv);
        c += op.weight * r.squaredNorm();
      }
    return c;
  };
  const double h = 1e-3;
  Eigen::MatrixXd Hd(T * nv, T * nv);
  Eigen::VectorXd gd(T * nv);
  for (int a = 0; a < T * nv; ++a) {
    Eigen::VectorXd ea = Eigen::VectorXd::Zero(T * nv);
    ea[a] = h;
    gd[a] = (cost(x + ea) - cost(x - ea)) / (2 * h);
    for (int b = 0; b < T * nv; ++b) {
      Eigen::VectorXd eb = Eigen::VectorXd::Zero(T * nv);
      eb[b] = h;
      Hd(a, b) = (cost(x + ea + eb) - cost(x + ea - eb) - cost(x - ea + eb) + cost(x - ea - eb)) / (4 * h * h);
    }
  }
  std::vector<Eigen::VectorXd> diff(T, Eigen::VectorXd::Zero(nv)), rhs(T, Eigen::VectorXd::Zero(nv));
  for (int t = 1; t < T; ++t) diff[t] = x.segment(t * nv, nv) - x.segment((t - 1) * nv, nv);
  std::vector<Eigen::MatrixXd> band(4, Eigen::MatrixXd::Zero(nv, T));
  add_smoothness_terms(ops, diff, band, rhs);
  // the normal equations are (1/2) of the cost's Hessian
  for (int t = 0; t < T; ++t)
    for (int o = 0; t + o < T; ++o)
      for (int v = 0; v < nv; ++v)
        for (int w = 0; w < nv; ++w) {
          const double expect = 0.5 * Hd(t * nv + v, (t + o) * nv + w);
          const double got = o < 4 && v == w ? band[o](v, t) : 0.0;
          EXPECT_NEAR(got, expect, 1e-5) << "frames " << t << ", " << t + o << " variables " << v << ", " << w;
        }
  for (int t = 0; t < T; ++t)
    for (int v = 0; v < nv; ++v) EXPECT_NEAR(rhs[t][v], -0.5 * gd[t * nv + v], 1e-6) << "frame " << t << " variable " << v;
  // an operator wider than the band is refused
  std::vector<Eigen::MatrixXd> narrow(2, Eigen::MatrixXd::Zero(nv, T));
  EXPECT_THROW(add_smoothness_terms(ops, diff, narrow, rhs), std::invalid_argument);
}

// The offline solve on noisy input with and without its jerk term: the term must lower the
// measured jerk, and the result keeps the hard limit and velocity guarantees.
TEST(OfflineSolver, JerkWeightLowersJerk) {
  const RobotModel m = g1(true);
  RetargetMap map = g1_map(m);
  map.contacts.clear();
  map.balance = false;
  HumanMotion h = human_from_robot(m, map, 60, 0.25);
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0, 0.01);
  for (auto& p : h.positions) p += Eigen::Vector3d(n(rng), n(rng), n(rng));
  RetargetOptions o;
  o.offline = true;
  o.offline_jerk_weight = 0;
  const RetargetResult a = retarget_sequence(m, map, h, o);
  o.offline_jerk_weight = 0.07;
  const RetargetResult b = retarget_sequence(m, map, h, o);
  Retargeter layout(m, map, h.names, h.twist_names, 30);
  const auto ma = compute_metrics(m, layout.tasks(), a.record, a.trajectory, a.seconds);
  const auto mb = compute_metrics(m, layout.tasks(), b.record, b.trajectory, b.seconds);
  EXPECT_LT(mb["jerk_mean"].get<double>(), 0.8 * ma["jerk_mean"].get<double>()) << ma.dump() << "\n" << mb.dump();
  EXPECT_EQ(mb["limit_violations"].get<long>(), 0);
  EXPECT_EQ(mb["velocity_violations"].get<long>(), 0);
}

TEST(Retarget, StepDoesNotAllocate) {
  const RobotModel m = g1(true);
  const RetargetMap map = g1_map(m);
  const HumanMotion h = human_from_robot(m, map, 10, 0.2);
  Retargeter r(m, map, h.names, h.twist_names, 30);
  r.calibrate(&h.at(0, 0));
  IkState s = r.initial_state();
  r.step(&h.at(0, 0), nullptr, s);
  if (!stickbot::test::AllocCounter::available()) GTEST_SKIP() << "allocation counting unavailable (sanitizer)";
  stickbot::test::AllocCounter counter;
  for (int t = 1; t < h.frames; ++t) r.step(&h.at(t, 0), nullptr, s);
  EXPECT_EQ(counter.count(), 0u);
}

TEST(AutoMap, FindsTheG1Limbs) {
  const RobotModel m = g1(false);
  const LimbDetection lb = detect_limbs(m);
  ASSERT_TRUE(lb.has_arms());
  ASSERT_TRUE(lb.has_legs());
  EXPECT_EQ(m.links[lb.left_arm.end].name, "left_wrist_yaw_link");
  EXPECT_EQ(m.links[lb.right_arm.end].name, "right_wrist_yaw_link");
  EXPECT_EQ(m.links[lb.left_arm.middle].name, "left_elbow_link");
  EXPECT_EQ(m.links[lb.left_leg.middle].name, "left_knee_link");
  EXPECT_EQ(m.links[lb.right_leg.end].name, "right_ankle_roll_link");
  EXPECT_EQ(m.links[lb.torso].name, "torso_link");
  EXPECT_EQ(m.links[lb.pelvis].name, "pelvis");
}

TEST(AutoMap, RealRobotsHaveTwoArms) {
  STICKBOT_REQUIRE_SHARED(shared);
  for (const auto& r : stickbot::test::real_robots()) {
    SCOPED_TRACE(r.name);
    const RobotModel m = load_urdf_file(shared + "/" + r.path);
    const LimbDetection lb = detect_limbs(m);
    EXPECT_TRUE(lb.has_arms());
    EXPECT_GT(m.links[lb.left_arm.start].parent >= 0 ? 1 : 0, 0);
    if (r.name != "pepper") EXPECT_TRUE(lb.has_legs());
    else EXPECT_FALSE(lb.has_legs());
    const RetargetMap map = auto_map(m, lb);
    RobotModel mf = load_urdf_file(shared + "/" + r.path, {map.floating_base});
    RetargetMap bound = map;
    EXPECT_NO_THROW(bound.bind(mf));
  }
}

// The head keypoint must be a point that can follow a human head: above the shoulders at the
// neutral pose (the G1 has no head joint, and its fallback head link is a waist link).
TEST(AutoMap, HeadPointIsAboveTheShoulders) {
  std::vector<RobotModel> robots;
  robots.push_back(g1(false));
  const std::string shared = stickbot::test::shared_dir();
  if (!shared.empty())
    for (const auto& r : stickbot::test::real_robots()) robots.push_back(load_urdf_file(shared + "/" + r.path));
  for (const RobotModel& m : robots) {
    SCOPED_TRACE(m.source);
    const LimbDetection lb = detect_limbs(m);
    const RetargetMap map = auto_map(m, lb);
    RobotData d(m);
    forward_kinematics(m, d, Pose{}, m.neutral_configuration());
    const double shoulders = 0.5 * (d.link_pose[lb.left_arm.start].p + d.link_pose[lb.right_arm.start].p).z();
    int head = -1;
    for (size_t i = 0; i < map.positions.size(); ++i)
      if (map.positions[i].human == "head") head = int(i);
    ASSERT_GE(head, 0);
    const MapPosition& p = map.positions[head];
    EXPECT_GT(d.link_pose[m.require_link(p.link)].act(p.offset).z(), shoulders + 0.02) << p.link;
  }
}

TEST(TrajectoryFiles, CsvRoundTripsThroughTheConfigurationReader) {
  const RobotModel m = g1(true);
  Trajectory tr;
  tr.fps = 30;
  for (const auto& j : m.joints) tr.joint_names.push_back(j.name);
  tr.q = Eigen::MatrixXd::Random(m.nq(), 3) * 0.3;
  tr.base.resize(3);
  tr.base[1].p = Eigen::Vector3d(0.1, -0.2, 0.7);
  tr.base[2].R = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const std::string dir = ::testing::TempDir();
  const std::string path = dir + "/traj_roundtrip.csv";
  write_trajectory(path, tr, TrajectoryFormat::Csv);
  const auto rows = read_configuration_csv(path, m);
  ASSERT_EQ(rows.size(), 3u);
  for (int t = 0; t < 3; ++t) {
    EXPECT_LT((rows[t].q - tr.q.col(t)).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LT((rows[t].base.p - tr.base[t].p).norm(), 1e-8);
    EXPECT_LT((rows[t].base.R - tr.base[t].R).cwiseAbs().maxCoeff(), 1e-7);
  }
  const std::string u = trajectory_text(tr, TrajectoryFormat::UnitreeCsv);
  const std::string first = u.substr(0, u.find('\n'));
  EXPECT_EQ(std::count(first.begin(), first.end(), ','), 7 + m.nq() - 1);  // x,y,z,qx,qy,qz,qw,q0..q28
  EXPECT_EQ(first.rfind("0,0,0,0,0,0,1,", 0), 0u) << first;
  write_trajectory(dir + "/traj.h5", tr, TrajectoryFormat::H5);
  EXPECT_TRUE(std::filesystem::exists(dir + "/traj.h5"));
}

TEST(HumanMotionIo, JsonRoundTripAndNullIsNaN) {
  HumanMotion h;
  h.fps = 30;
  h.frames = 2;
  h.names = {"pelvis", "l_hand"};
  h.positions = {{0, 0, 1}, {0.3, 0.2, 1.1}, {0, 0.01, 1}, {0.31, 0.2, 1.1}};
  h.twist_names = {"l_forearm"};
  h.twists = {0.1, 0.2};
  const std::string path = ::testing::TempDir() + "/kp.json";
  { std::ofstream(path) << human_motion_json(h); }
  const HumanMotion r = read_human_motion_json(path);
  ASSERT_EQ(r.frames, 2);
  EXPECT_EQ(r.names, h.names);
  EXPECT_LT((r.at(1, 1) - h.at(1, 1)).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(r.twist(1, 0), 0.2);
  { std::ofstream(path) << R"({"fps": 30, "names": ["pelvis"], "positions": [[[0, 0, 1]], [[0, null, 1]]]})"; }
  EXPECT_THROW(read_human_motion_json(path).validate(), std::invalid_argument);
}

TEST(RetargetMap, EveryShippedMapBindsToItsAuthoredRobot) {
  for (const char* name : {"g1_29dof", "g1_23dof", "h1", "nao", "pepper"}) {
    SCOPED_TRACE(name);
    const RobotSpec spec = resolve_robot(name);
    ASSERT_FALSE(spec.map.empty());
    RetargetMap map = load_map_file(spec.map);
    const RobotModel m = load_urdf_file(spec.urdf, {map.floating_base});
    EXPECT_NO_THROW(map.bind(m));
    // and runs on a synthetic standing human made of the map's own rest points
    map.bind(m);
    const HumanMotion h = human_from_robot(m, map, 5, 0.0);
    const RetargetResult r = retarget_sequence(m, map, h, RetargetOptions{});
    Retargeter layout(m, map, h.names, h.twist_names, 30);
    const auto mt = compute_metrics(m, layout.tasks(), r.record, r.trajectory, r.seconds);
    EXPECT_LT(mt["keypoint_err_m_mean"].get<double>(), 0.01) << mt.dump();
  }
}

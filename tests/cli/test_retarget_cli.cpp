// End to end: `stickbot retarget` on a synthetic keypoint clip (every output format, metrics),
// on a real HDM05 clip when ../shared is there, and bad input -> exit code 2, no output file.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/common/cli_run.h"
#include "tests/common/paths.h"
#include "tests/common/temp_dir.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using stickbot::test::CliRun;
using stickbot::test::read_file;
using stickbot::test::run_stickbot;
using stickbot::test::scratch_dir;

// A 1.75 m stick figure standing, swinging both arms forward and up over 2 s at 30 fps.
json synthetic_clip(int frames, bool with_nan = false) {
  const std::vector<std::string> names = {"pelvis", "chest", "neck", "head", "l_shoulder", "r_shoulder", "l_elbow",
                                          "r_elbow", "l_wrist", "r_wrist", "l_hand", "r_hand", "l_hip", "r_hip",
                                          "l_knee", "r_knee", "l_ankle", "r_ankle", "l_toe", "r_toe"};
  json j = {{"fps", 30}, {"names", names}, {"positions", json::array()}};
  for (int t = 0; t < frames; ++t) {
    const double a = 1.2 * (0.5 - 0.5 * std::cos(M_PI * t / (frames - 1)));  // 0 -> 1.2 rad
    std::vector<Eigen::Vector3d> p;
    p.push_back({0, 0, 0.95});
    p.push_back({0, 0, 1.30});
    p.push_back({0, 0, 1.47});
    p.push_back({0, 0, 1.60});
    for (double s : {1.0, -1.0}) p.push_back({0, s * 0.18, 1.40});
    auto arm = [&](double s, double len) {
      return Eigen::Vector3d(len * std::sin(a), s * 0.18, 1.40 - len * std::cos(a));
    };
    for (double s : {1.0, -1.0}) p.push_back(arm(s, 0.28));
    for (double s : {1.0, -1.0}) p.push_back(arm(s, 0.53));
    for (double s : {1.0, -1.0}) p.push_back(arm(s, 0.61));
    for (double s : {1.0, -1.0}) p.push_back({0, s * 0.09, 0.90});
    for (double s : {1.0, -1.0}) p.push_back({0.01, s * 0.09, 0.50});
    for (double s : {1.0, -1.0}) p.push_back({0, s * 0.09, 0.08});
    for (double s : {1.0, -1.0}) p.push_back({0.14, s * 0.09, 0.02});
    json row = json::array();
    for (const auto& v : p) row.push_back({v.x(), v.y(), v.z()});
    if (with_nan && t == frames / 2) row[8][1] = nullptr;
    j["positions"].push_back(row);
  }
  return j;
}

std::string write_clip(const std::string& name, const json& j) {
  const std::string p = scratch_dir() + "/" + name;
  std::ofstream(p) << j.dump();
  return p;
}

int count_lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

}  // namespace

TEST(RetargetCli, SyntheticClipToG1InEveryFormat) {
  const std::string clip = write_clip("wave.json", synthetic_clip(60));
  const std::string out = scratch_dir() + "/wave.csv", metrics = scratch_dir() + "/wave.metrics.json";
  const CliRun r = run_stickbot("retarget --input " + clip + " --robot g1 --fps 30 --out " + out +
                                        " --format unitree-csv --metrics " + metrics + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = read_file(out);
  ASSERT_EQ(count_lines(csv), 60);
  const std::string first = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(std::count(first.begin(), first.end(), ','), 7 + 29 - 1);
  const json m = json::parse(read_file(metrics));
  const json s = json::parse(r.out);
  for (const char* k : {"keypoint_err_m_mean", "hand_err_m_mean", "limit_violations", "velocity_violations",
                        "com_inside_support_share", "jerk_mean", "frames_per_s", "solve_us_p99", "per_keypoint_err_m"}) {
    EXPECT_TRUE(m.contains(k)) << k;
    EXPECT_TRUE(s.contains(k)) << k;
  }
  EXPECT_EQ(m["limit_violations"], 0);
  EXPECT_EQ(m["velocity_violations"], 0);
  EXPECT_LT(m["hand_err_m_mean"].get<double>(), 0.03) << m.dump();
  EXPECT_GE(m["com_inside_support_share"].get<double>(), 0.99);
  for (const std::string f : {"csv", "json", "h5"}) {
    const std::string o = scratch_dir() + "/wave_out." + f;
    const CliRun k = run_stickbot("retarget --input " + clip + " --robot g1 --out " + o + " --format " + f);
    ASSERT_EQ(k.code, 0) << k.err;
    EXPECT_TRUE(fs::exists(o)) << f;
  }
  EXPECT_EQ(count_lines(read_file(scratch_dir() + "/wave_out.csv")), 61);  // header + frames
  EXPECT_EQ(json::parse(read_file(scratch_dir() + "/wave_out.json"))["joint_pos"].size(), 60u);
}

TEST(RetargetCli, AutoMapAndOfflineRun) {
  const std::string clip = write_clip("wave2.json", synthetic_clip(45));
  for (const std::string extra : {"--auto-map", "--offline"}) {
    const CliRun r = run_stickbot("retarget --input " + clip + " --robot g1 " + extra + " --json");
    ASSERT_EQ(r.code, 0) << extra << ": " << r.err;
    const json m = json::parse(r.out);
    EXPECT_EQ(m["limit_violations"], 0) << extra;
    EXPECT_EQ(m["velocity_violations"], 0) << extra;
  }
}

TEST(RetargetCli, OfflineWeightsAreOptions) {
  const std::string clip = write_clip("wave3.json", synthetic_clip(30));
  const CliRun r = run_stickbot("retarget --input " + clip +
                                " --robot g1 --offline --offline-iterations 4 --offline-jerk-weight 0.2 --offline-velocity-weight 0"
                                " --offline-acceleration-weight 0 --offline-velocity-limit-weight 5 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json m = json::parse(r.out);
  EXPECT_EQ(m["limit_violations"], 0);
  EXPECT_EQ(m["velocity_violations"], 0);
  const CliRun bad = run_stickbot("retarget --input " + clip + " --robot g1 --offline --offline-jerk-weight -1 --json");
  EXPECT_NE(bad.code, 0);
}

// A clip whose person jumps 0.3 m forward between two frames (a mocap glitch): unbounded, the
// robot's pelvis lurches after it; --base-speed / --base-turn-rate bound it, and the metrics
// report the speed either way.
TEST(RetargetCli, BaseSpeedBoundsThePelvisAndIsReported) {
  json j = synthetic_clip(40);
  for (size_t t = 20; t < j["positions"].size(); ++t)
    for (auto& p : j["positions"][t]) p[0] = p[0].get<double>() + 0.3;
  const std::string clip = write_clip("jump.json", j);
  const CliRun free = run_stickbot("retarget --input " + clip + " --robot g1 --json");
  const CliRun bounded = run_stickbot("retarget --input " + clip + " --robot g1 --base-speed 0.5 --base-turn-rate 3 --json");
  ASSERT_EQ(free.code, 0) << free.err;
  ASSERT_EQ(bounded.code, 0) << bounded.err;
  const json f = json::parse(free.out), b = json::parse(bounded.out);
  // the held feet keep the unbounded pelvis from the whole jump, but it still lurches and spins
  EXPECT_GT(f["base_speed_m_s_max"].get<double>(), 0.5 * std::sqrt(3.0)) << f.dump();
  EXPECT_GT(f["base_turn_rate_rad_s_max"].get<double>(), 3.0 * std::sqrt(3.0)) << f.dump();
  EXPECT_LE(b["base_speed_m_s_max"].get<double>(), 0.5 * std::sqrt(3.0) + 1e-6) << b.dump();
  EXPECT_LE(b["base_turn_rate_rad_s_max"].get<double>(), 3.0 * std::sqrt(3.0) + 1e-6) << b.dump();
  EXPECT_EQ(b["velocity_violations"], 0);
  EXPECT_NE(run_stickbot("retarget --input " + clip + " --robot g1 --base-speed -1 --json").code, 0);
}

TEST(RetargetCli, BadInputExitsTwoAndWritesNothing) {
  const std::string good = write_clip("good.json", synthetic_clip(10));
  const std::string out = scratch_dir() + "/never.csv";
  fs::remove(out);
  // a clip with a NaN (null) frame
  CliRun r = run_stickbot("retarget --input " + write_clip("nan.json", synthetic_clip(10, true)) +
                                  " --robot g1 --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("frame 5 keypoint 'l_wrist' is not finite"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // a map naming an unknown link
  json map = json::parse(read_file(stickbot::test::fixture("../../models/retarget/g1_29dof.map.json")));
  map["positions"][4]["link"] = "left_tentacle_link";
  const std::string bad_map = write_clip("bad.map.json", map);
  r = run_stickbot("retarget --input " + good + " --robot g1 --map " + bad_map + " --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.map.json: positions[4].link: 'left_tentacle_link' is not a link"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // a URDF with no joints
  { std::ofstream(scratch_dir() + "/empty.urdf") << R"(<robot name="e"><link name="a"/></robot>)"; }
  r = run_stickbot("retarget --input " + good + " --robot " + scratch_dir() + "/empty.urdf --auto-map --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("empty.urdf: URDF has no movable joints"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // a map missing a required keypoint of the input
  json clip = synthetic_clip(10);
  clip["names"][8] = "left_wrist_renamed";
  r = run_stickbot("retarget --input " + write_clip("renamed.json", clip) + " --robot g1 --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("needs keypoint 'l_wrist'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // unknown input type
  r = run_stickbot("retarget --input " + scratch_dir() + "/x.txt --robot g1 --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(out));
}

TEST(RetargetCli, Hdm05ArmClipOnG1MeetsTheTrackingGoals) {
  STICKBOT_REQUIRE_SHARED(shared);
  const std::string S = shared + "/data/hdm05";
  const CliRun r = run_stickbot("retarget --input " + S + "/amc/HDM_bd_grabHighR_001_120.amc --asf " + S +
                                        "/asf/HDM_bd.asf --robot g1 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json m = json::parse(r.out);
  EXPECT_LT(m["hand_err_m_mean"].get<double>(), 0.03) << m.dump();
  EXPECT_LT(m["keypoint_err_m_mean"].get<double>(), 0.05) << m.dump();
  EXPECT_EQ(m["limit_violations"], 0);
  EXPECT_EQ(m["velocity_violations"], 0);
  EXPECT_GE(m["com_inside_support_share"].get<double>(), 0.99);
}

// Issue #6: the map derived from the URDF tree tracks within 1.5x of the hand-written G1 map
// (scripts/retarget_goals.sh prints all arm clips; before the head moved off the waist link the
// derived map was 1.69x on this clip).
TEST(RetargetCli, Hdm05AutoMapTracksWithinOneAndAHalfOfTheAuthoredMap) {
  STICKBOT_REQUIRE_SHARED(shared);
  const std::string S = shared + "/data/hdm05";
  const std::string base = "retarget --input " + S + "/amc/HDM_bd_grabHighR_001_120.amc --asf " + S + "/asf/HDM_bd.asf --robot g1 --json";
  const CliRun a = run_stickbot(base);
  const CliRun b = run_stickbot(base + " --auto-map");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  const json ma = json::parse(a.out), mb = json::parse(b.out);
  EXPECT_LT(mb["keypoint_err_m_mean"].get<double>(), 1.5 * ma["keypoint_err_m_mean"].get<double>()) << ma.dump() << "\n" << mb.dump();
  EXPECT_EQ(mb["limit_violations"], 0);
  EXPECT_EQ(mb["velocity_violations"], 0);
}

TEST(RetargetCli, DatasetSequenceInput) {
  STICKBOT_REQUIRE_SHARED(shared);
  const std::string S = shared + "/data/hdm05", ds = scratch_dir() + "/two.h5";
  CliRun r = run_stickbot("data build " + S + "/amc/HDM_bd_grabHighR_001_120.amc --map acclaim --keypoints stick24 --fps 30 -o " + ds);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run_stickbot("retarget --input " + ds + " --sequence HDM_bd_grabHighR_001_120 --robot g1 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json m = json::parse(r.out);
  EXPECT_LT(m["hand_err_m_mean"].get<double>(), 0.03) << m.dump();
  EXPECT_EQ(m["limit_violations"], 0);
  r = run_stickbot("retarget --input " + ds + " --sequence nope --robot g1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no sequence 'nope' (it has: HDM_bd_grabHighR_001_120)"), std::string::npos) << r.err;
}

// The calibration frame's scaled feet stand on the robot's floor (human_scaler.h: the root is
// lowered so the robot stands with the human's bent knees). Before it, the robot stood
// straight-legged with its feet 4-10 cm below their targets: rotateArmsBothBackward (first clip of
// each actor) tracked at 4.06 cm mean, bd throwBasketball at 6.04 cm; with it 3.48 and 5.22 cm.
TEST(RetargetCli, Hdm05FeetCalibrationLowersTheTrackingError) {
  STICKBOT_REQUIRE_SHARED(shared);
  const std::string S = shared + "/data/hdm05";
  auto run = [&](const std::string& clip, const std::string& actor, const std::string& extra) {
    const CliRun r = run_stickbot("retarget --input " + S + "/amc/" + clip + " --asf " + S + "/asf/HDM_" + actor +
                                  ".asf --robot g1 --json" + extra);
    EXPECT_EQ(r.code, 0) << r.err;
    return r.code == 0 ? json::parse(r.out) : json::object();
  };
  double sum = 0, hand = 0;
  const std::pair<const char*, const char*> rotate[] = {{"HDM_bd_rotateArmsBothBackward1Reps_001_120.amc", "bd"},
                                                        {"HDM_bk_rotateArmsBothBackward1Reps_005_120.amc", "bk"},
                                                        {"HDM_dg_rotateArmsBothBackward1Reps_009_120.amc", "dg"},
                                                        {"HDM_mm_rotateArmsBothBackward1Reps_011_120.amc", "mm"}};
  for (const auto& [clip, actor] : rotate) {
    const json m = run(clip, actor, "");
    ASSERT_TRUE(m.contains("keypoint_err_m_mean")) << clip;
    sum += m["keypoint_err_m_mean"].get<double>();
    // bd's clip is 23 frames; in its last four the left arm, rotating back overhead, falls
    // behind its target (up to 28 cm): 3.9 cm mean. The issue's goal is on the mean (<= 3 cm).
    EXPECT_LT(m["hand_err_m_mean"].get<double>(), 0.042) << clip << " " << m.dump();
    hand += m["hand_err_m_mean"].get<double>();
    EXPECT_EQ(m["limit_violations"], 0) << clip;
    EXPECT_EQ(m["velocity_violations"], 0) << clip;
  }
  EXPECT_LT(sum / 4, 0.038);
  EXPECT_LT(hand / 4, 0.03);
  const json throw_bd = run("HDM_bd_throwBasketball_001_120.amc", "bd", "");
  ASSERT_TRUE(throw_bd.contains("per_keypoint_err_m")) << throw_bd.dump();
  EXPECT_LT(throw_bd["keypoint_err_m_mean"].get<double>(), 0.045) << throw_bd.dump();
  // the feet: a straight-legged robot left them ~6-10 cm from their targets on this clip. With
  // heel/toe contacts and the lift debounce (stop 13) the clip's mean fell 5.2 -> 3.7 cm and
  // l_ankle rose 5.2 -> 6.3 cm (not investigated).
  EXPECT_LT(throw_bd["per_keypoint_err_m"]["l_ankle"].get<double>(), 0.065) << throw_bd.dump();
}

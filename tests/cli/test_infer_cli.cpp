// `stickbot infer` and `stickbot bench infer` as a user runs them: a JSON Lines stream with
// malformed lines (counted, reported, skipped), --stats --json, replay equivalence with
// `stickbot retarget` (per-frame mode) on a recorded clip, input silence on a live pipe,
// SIGTERM on a live UDP input (flush, stats, exit 0), bad input -> exit 2, the bench's JSON
// lines, and the end-to-end run of a held-out HDM05 clip through trained models (../shared).
#include <gtest/gtest.h>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "data/camera.h"
#include "data/dataset.h"
#include "infer/runtime/model_files.h"
#include "tests/common/cli_run.h"
#include "tests/common/paths.h"
#include "tests/common/temp_dir.h"

using namespace stickbot;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string l; std::getline(s, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

// Runs a shell script (it may start build/stickbot as $SB); captures stdout / stderr.
test::CliRun run_script(const test::TempDir& d, const std::string& script) {
  const std::string sh = d.file("run.sh"), o = d.file("script.out"), e = d.file("script.err");
  std::ofstream(sh) << "SB=" << test::binary_dir() << "/stickbot\n" << script << "\n";
  const int st = std::system(("bash " + sh + " > " + o + " 2> " + e + " < /dev/null").c_str());
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(o), slurp(e)};
}

// The sequence's world keypoints (or camera `cam`'s pixels) as the JSON Lines stream.
std::string stream_of(const data::Sequence& s, int dims, int cam = 0) {
  std::string out;
  const int K = s.K();
  for (int t = 0; t < s.frames; ++t) {
    json row = json::array();
    for (int k = 0; k < K; ++k) {
      if (dims == 3) {
        const float* p = &s.keypoints3d[(size_t(t) * K + k) * 3];
        row.push_back({double(p[0]), double(p[1]), double(p[2])});
      } else {
        const float* p = &s.cameras[size_t(cam)].keypoints2d[(size_t(t) * K + k) * 2];
        row.push_back({double(p[0]), double(p[1]), 1.0});
      }
    }
    out += json({{"t", t / s.fps}, {dims == 3 ? "keypoints3d" : "keypoints2d", row}}).dump() + "\n";
  }
  return out;
}

// Commands of `stickbot infer --format json` (after the header line).
std::vector<json> commands_of(const std::string& out) {
  std::vector<json> c;
  const std::vector<std::string> l = lines_of(out);
  for (size_t i = 1; i < l.size(); ++i) c.push_back(json::parse(l[i]));
  return c;
}

json stats_of(const std::string& err) {
  const std::vector<std::string> l = lines_of(err);
  for (auto it = l.rbegin(); it != l.rend(); ++it)
    if (!it->empty() && (*it)[0] == '{') return json::parse(*it);
  return json();
}

// A generated dataset of one subject, one take (30 fps, one camera); cached per test process.
const std::string& generated(const test::TempDir& d) {
  static std::string path;
  static std::unique_ptr<test::TempDir> keep;
  (void)d;
  if (path.empty()) {
    keep = std::make_unique<test::TempDir>();
    path = keep->file("g.h5");
    const test::CliRun g = test::run_stickbot("data generate --out " + path + " --subjects 1 --takes 1 --reps 1 --cameras 1 --fps 30");
    EXPECT_EQ(g.code, 0) << g.err;
  }
  return path;
}

// max |q_infer - q_retarget| over every frame, joint and base coordinate: `stickbot retarget
// --lift-lookahead L` (per-frame mode) against `stickbot infer --filter none --lookahead L` on
// the same clip (L = 0: both causal, the defaults; L = 0.4: weight shifted before foot lifts). The safety layer stays on, its base speed cap raised to
// 10 m/s: the per-frame retargeter moves the pelvis 0.21 m in one frame (6.2 m/s) at frame 6 of
// HDM_bd_grabHighR_001, which the default 5 m/s cap would (rightly) clamp.
double replay_difference(const test::TempDir& d, const std::string& ds, const std::string& seq, const std::string& robot,
                         const std::string& lookahead, long* frames) {
  const data::Sequence s = data::read_sequence(ds, seq);
  std::ofstream(d.file("clip.jsonl")) << stream_of(s, 3);
  const test::CliRun r = test::run_stickbot("retarget --input " + ds + " --sequence " + seq + " --robot " + robot +
                                            " --lift-lookahead " + lookahead + " --format json --out " + d.file("offline.json"));
  EXPECT_EQ(r.code, 0) << r.err;
  const test::CliRun i = test::run_stickbot("infer --input " + d.file("clip.jsonl") + " --keypoints " + s.keypoint_set +
                                            " --up " + s.meta.up_axis + " --fps " + std::to_string(s.fps) + " --robot " +
                                            robot + " --filter none --lookahead " + lookahead + " --max-base-speed 10 --stats --json -q");
  EXPECT_EQ(i.code, 0) << i.err;
  const json offline = json::parse(slurp(d.file("offline.json")));
  const std::vector<json> live = commands_of(i.out);
  const json& q = offline.at("joint_pos");
  EXPECT_EQ(live.size(), q.size());
  EXPECT_EQ(json::parse(lines_of(i.out).at(0)).at("joint_names"), offline.at("joint_names"));
  double diff = 0;
  long first_bad = -1;
  for (size_t t = 0; t < std::min(live.size(), q.size()); ++t) {
    if (first_bad < 0 && diff > 1e-9) first_bad = long(t) - 1;
    const json& a = live[t].at("q");
    EXPECT_EQ(a.size(), q[t].size());
    for (size_t j = 0; j < std::min(a.size(), q[t].size()); ++j)
      diff = std::max(diff, std::abs(a[j].get<double>() - q[t][j].get<double>()));
    for (int c = 0; c < 3; ++c)
      diff = std::max(diff, std::abs(live[t].at("base")[size_t(c)].get<double>() - offline.at("root_pos")[t][size_t(c)].get<double>()));
  }
  if (first_bad >= 0) std::fprintf(stderr, "replay: first frame differing by more than 1e-9: %ld\n", first_bad);
  const json st = stats_of(i.err);
  EXPECT_EQ(st.value("limit_violations", -1), 0);
  EXPECT_EQ(st.value("lines_rejected", -1), 0);
  *frames = long(live.size());
  return diff;
}

}  // namespace

TEST(InferCli, MalformedLinesAreCountedReportedAndSkipped) {
  test::TempDir d;
  const std::string ds = generated(d);
  const data::Sequence s = data::read_sequence(ds, data::list_sequences(ds).at(0));
  std::vector<std::string> good = lines_of(stream_of(s, 3));
  good.resize(std::min<size_t>(good.size(), 60));
  std::string text;
  int bad = 0;
  const std::vector<std::string> garbage = {"not json", "{\"keypoints3d\": [[1, 2]]}", "[1, 2, 3]",
                                            "{\"keypoints3d\": [[1,2,3]]}", "{\"keypoints3d\": [[\"a\", 2, 3]]}",
                                            "{\"keypoints3d\": [[1,2,3]], \"keypoints2d\": [[1,2]]}", "{\"t\": 1,"};
  for (size_t t = 0; t < good.size(); ++t) {
    text += good[t] + "\n";
    if (t % 9 == 4) text += garbage[size_t(bad++) % garbage.size()] + "\n";
  }
  text += "\n   \n";  // blank lines are not frames
  std::ofstream(d.file("s.jsonl")) << text;
  // from stdin
  const test::CliRun r = run_script(d, "$SB infer --keypoints " + s.keypoint_set + " --up y --robot g1 --stats --json < " +
                                           d.file("s.jsonl"));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> out = lines_of(r.out);
  ASSERT_FALSE(out.empty());
  const json header = json::parse(out[0]);
  EXPECT_EQ(header["stickbot"], "infer");
  EXPECT_EQ(header["joint_names"].size(), 29u);
  const std::vector<json> cmds = commands_of(r.out);
  EXPECT_EQ(cmds.size(), good.size());
  for (const json& c : cmds) {
    EXPECT_EQ(c["q"].size(), 29u);
    EXPECT_TRUE(c.contains("t") && c.contains("status"));
  }
  const json st = stats_of(r.err);
  for (const char* k : {"frames_in", "frames_out", "frames_held", "lines_rejected", "latency_us_p50", "latency_us_p99",
                        "limit_violations"})
    EXPECT_TRUE(st.contains(k)) << k << " in " << st.dump();
  EXPECT_EQ(st["lines_rejected"], bad);
  EXPECT_EQ(st["frames_in"], long(good.size()) + bad);
  EXPECT_EQ(st["frames_out"], long(good.size()));
  EXPECT_EQ(st["limit_violations"], 0);
  EXPECT_EQ(st["velocity_violations"], 0);
  EXPECT_GT(st["latency_us_p99"].get<double>(), 0);
  EXPECT_NE(r.err.find("rejected"), std::string::npos) << "rejections are reported on stderr";
  // the same as CSV to a file, with a unitree-csv recording
  const test::CliRun c = test::run_stickbot("infer --input " + d.file("s.jsonl") + " --keypoints " + s.keypoint_set +
                                            " --up y --robot g1 --format csv --out " + d.file("o.csv") + " --record " +
                                            d.file("rec.csv") + " -q");
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_TRUE(c.out.empty()) << "data goes to --out";
  const std::vector<std::string> csv = lines_of(slurp(d.file("o.csv")));
  ASSERT_EQ(csv.size(), good.size() + 1);
  EXPECT_EQ(csv[0].rfind("time,x,y,z,qx,qy,qz,qw,", 0), 0u);
  const std::vector<std::string> rec = lines_of(slurp(d.file("rec.csv")));
  ASSERT_EQ(rec.size(), good.size());
  EXPECT_EQ(std::count(rec[0].begin(), rec[0].end(), ','), 7 + 29 - 1);
}

TEST(InferCli, ReplayEquivalenceWithRetargetPerFrame) {
  test::TempDir d;
  const std::string ds = generated(d);
  for (const char* lookahead : {"0", "0.4"}) {
    long frames = 0;
    const double diff = replay_difference(d, ds, data::list_sequences(ds).at(0), "g1", lookahead, &frames);
    EXPECT_GT(frames, 30);
    EXPECT_LE(diff, 1e-9) << "infer --filter none vs retarget over " << frames << " frames, look-ahead " << lookahead;
    RecordProperty(std::string("max_difference_lookahead_") + lookahead, std::to_string(diff));
    std::fprintf(stderr, "replay equivalence (generated clip, look-ahead %s s): %ld frames, max |difference| %.3g\n", lookahead,
                 frames, diff);
  }
}

TEST(InferCli, ReplayEquivalenceOnAnHdm05Clip) {
  STICKBOT_REQUIRE_SHARED(shared);
  test::TempDir d;
  const std::string ds = d.file("hdm.h5");
  const test::CliRun b = test::run_stickbot("data build " + shared + "/data/hdm05/amc/HDM_bd_grabHighR_001_120.amc --map acclaim "
                                            "--keypoints stick24 --fps 30 -o " + ds);
  ASSERT_EQ(b.code, 0) << b.err;
  for (const char* lookahead : {"0", "0.4"}) {
    long frames = 0;
    const double diff = replay_difference(d, ds, "HDM_bd_grabHighR_001_120", "g1", lookahead, &frames);
    EXPECT_GT(frames, 50);
    EXPECT_LE(diff, 1e-9) << "look-ahead " << lookahead;
    RecordProperty(std::string("max_difference_lookahead_") + lookahead, std::to_string(diff));
    std::fprintf(stderr, "replay equivalence (HDM05 bd grabHighR 001, look-ahead %s s): %ld frames, max |difference| %.3g\n",
                 lookahead, frames, diff);
  }
}

TEST(InferCli, SilenceOnALivePipeHoldsThenResumes) {
  test::TempDir d;
  const std::string ds = generated(d);
  const data::Sequence s = data::read_sequence(ds, data::list_sequences(ds).at(0));
  const std::vector<std::string> l = lines_of(stream_of(s, 3));
  ASSERT_GE(l.size(), 40u);
  std::string a, b;
  for (size_t t = 0; t < 20; ++t) a += l[t] + "\n";
  for (size_t t = 20; t < 40; ++t) b += l[t] + "\n";
  std::ofstream(d.file("a.jsonl")) << a;
  std::ofstream(d.file("b.jsonl")) << b;
  const test::CliRun r = run_script(d, "(cat " + d.file("a.jsonl") + "; sleep 2; cat " + d.file("b.jsonl") +
                                           ") | $SB infer --keypoints " + s.keypoint_set +
                                           " --up y --robot g1 --timeout 0.3 --stats --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<json> cmds = commands_of(r.out);
  long timeouts = 0;
  for (const json& c : cmds) timeouts += c["status"] == "timeout";
  // 2 s between the halves, minus the start-up and the 0.3 s timeout: more than 0.5 s at 30 Hz
  EXPECT_GT(timeouts, 15);
  EXPECT_EQ(long(cmds.size()) - timeouts, 40);
  EXPECT_NE(r.err.find("holding the last safe pose"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("input resumed"), std::string::npos) << r.err;
  const json st = stats_of(r.err);
  EXPECT_EQ(st["limit_violations"], 0);
  EXPECT_EQ(st["velocity_violations"], 0);
  EXPECT_GE(st["timeouts"].get<long>(), 1);
}

TEST(InferCli, SigtermOnALiveUdpInputFlushesWritesStatsAndExitsZero) {
  test::TempDir d;
  const std::string ds = generated(d);
  const data::Sequence s = data::read_sequence(ds, data::list_sequences(ds).at(0));
  const std::vector<std::string> l = lines_of(stream_of(s, 3));
  std::string sends;
  for (size_t t = 0; t < 30; ++t) {
    std::ofstream(d.file("f" + std::to_string(t))) << l[t];
    sends += "cat " + d.file("f" + std::to_string(t)) + " > /dev/udp/127.0.0.1/$PORT; sleep 0.01\n";
  }
  const int port = 20000 + int(::getpid() % 20000);
  const test::CliRun r = run_script(
      d, "PORT=" + std::to_string(port) + "\n$SB infer --input udp://127.0.0.1:$PORT --keypoints " + s.keypoint_set +
             " --up y --robot g1 --timeout 0 --keep-all --out " + d.file("cmd.jsonl") + " --stats --json &\nPID=$!\nsleep 1.5\n" +
             sends + "sleep 0.5\nkill -TERM $PID\nwait $PID\necho \"exit=$?\"");
  EXPECT_NE(r.out.find("exit=0"), std::string::npos) << r.out << r.err;
  const std::vector<json> cmds = commands_of(slurp(d.file("cmd.jsonl")));
  EXPECT_EQ(cmds.size(), 30u) << "every command flushed before exit";
  const json st = stats_of(r.err);
  EXPECT_EQ(st.value("frames_in", -1), 30) << r.err;
  EXPECT_EQ(st.value("limit_violations", -1), 0);
  EXPECT_NE(r.err.find("signal"), std::string::npos) << r.err;
}

TEST(InferCli, BadInputIsExitCodeTwoWithAClearMessage) {
  test::TempDir d;
  auto expect_error = [](const test::CliRun& r, const std::string& what) {
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  };
  expect_error(test::run_stickbot("infer --input " + d.file("none.jsonl") + " --keypoints stick24 --robot g1"), "none.jsonl");
  expect_error(test::run_stickbot("infer --keypoints no_such_set --robot g1"), "no_such_set");
  expect_error(test::run_stickbot("infer --keypoints stick24 --robot no_such_robot"), "no_such_robot");
  expect_error(test::run_stickbot("infer --keypoints stick24 --dims 2 --robot g1"), "--lift-model");
  expect_error(test::run_stickbot("infer --keypoints stick24 --robot g1 --lift-model " + d.file("x.h5")), "x.h5");
  expect_error(test::run_stickbot("infer --keypoints stick24 --robot g1 --input udp://10.1.2.3:9000"), "udp://10.1.2.3:9000");
  expect_error(test::run_stickbot("infer --keypoints stick24 --robot g1 --input udp://127.0.0.1:0"), "port");
  expect_error(test::run_stickbot("infer --keypoints stick24 --robot g1 --bogus"), "bogus");
}

TEST(InferCli, BenchInferPrintsJsonLines) {
  const test::CliRun r = test::run_stickbot("bench infer --robot g1 --seconds 0.3 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  std::map<std::string, std::map<std::string, double>> v;
  for (const std::string& l : lines_of(r.out)) {
    const json j = json::parse(l);
    EXPECT_EQ(j["impl"], "stickbot");
    EXPECT_EQ(j["threads"], 1);
    v[j["case"].get<std::string>()][j["what"].get<std::string>()] = j["value"].get<double>();
    if (j["case"] == "g1_2d_lift_rot_ik") {
      EXPECT_GT(j["lift_params"].get<long>(), 4000000) << "the paper-sized Martinez network";
      EXPECT_EQ(j["rot_params"].get<long>(), 12792 + 52 * 64) << "the STONES network with its 52 limb-frame inputs";
      EXPECT_EQ(j["limit_violations"], 0);
    }
  }
  for (const char* c : {"g1_3d_ik", "g1_2d_lift_rot_ik", "g1_2d_lift_rot_ik_120hz"})
    for (const char* w : {"latency_us_p50", "latency_us_p99", "frames_per_s"}) EXPECT_GT(v[c][w], 0) << c << " " << w;
}

TEST(InferCli, OpenPoseFolderThroughALiftingModel) {
  // OpenPose --write_json output (BODY_25, one file per frame, some people missing) -> coco17 ->
  // an (untrained) lifting model -> G1: every file is a frame, missing people are empty frames.
  test::TempDir d;
  infer::UntrainedModelSpec lift;
  lift.config = "martinez_fast";
  lift.keypoint_set = "coco17";
  lift.input_std = 300;
  lift.output_std = 0.05;
  // around a standing COCO person (root-relative camera frame: x right, y down, z forward)
  const double pose[17][3] = {{0, -1.6, 0}, {0.03, -1.63, 0}, {-0.03, -1.63, 0}, {0.07, -1.6, 0.05}, {-0.07, -1.6, 0.05},
                              {0.18, -1.4, 0}, {-0.18, -1.4, 0}, {0.2, -1.12, 0}, {-0.2, -1.12, 0}, {0.2, -0.87, 0},
                              {-0.2, -0.87, 0}, {0.09, -0.9, 0}, {-0.09, -0.9, 0}, {0.09, -0.5, 0}, {-0.09, -0.5, 0},
                              {0.09, -0.08, 0}, {-0.09, -0.08, 0}};
  for (int k = 0; k < 17; ++k)  // coco17 has no root keypoint of its own: all 17 are outputs
    for (int c = 0; c < 3; ++c) lift.output_mean.push_back(pose[k][c] + (c == 1 ? 0.9 : 0.0));
  infer::write_untrained_model(d.file("lift.h5"), lift);
  fs::create_directories(d.file("op"));
  // BODY_25 index of each coco17 keypoint (nose, eyes, ears, shoulders, elbows, wrists, hips, knees, ankles)
  const int body25[17] = {0, 16, 15, 18, 17, 5, 2, 6, 3, 7, 4, 12, 9, 13, 10, 14, 11};
  for (int t = 0; t < 40; ++t) {
    std::vector<double> kp(75, 0.0);
    for (int k = 0; k < 17; ++k) {
      kp[size_t(body25[k]) * 3] = 500 + 1000 * pose[k][0] / 3.0 + 20 * std::sin(0.2 * t) * (k >= 7 && k <= 10);
      kp[size_t(body25[k]) * 3 + 1] = 500 + 1000 * (pose[k][1] + 0.9) / 3.0;
      kp[size_t(body25[k]) * 3 + 2] = 0.9;
    }
    const json doc = t % 10 == 7 ? json({{"version", 1.3}, {"people", json::array()}})
                                 : json({{"version", 1.3}, {"people", {{{"person_id", {-1}}, {"pose_keypoints_2d", kp}}}}});
    char name[64];
    std::snprintf(name, sizeof name, "/op/clip_%012d_keypoints.json", t);
    std::ofstream(d.path() + name) << doc.dump(2);
  }
  const test::CliRun r = test::run_stickbot("infer --input " + d.file("op") + " --input-format openpose --keypoints coco17 "
                                            "--lift-model " + d.file("lift.h5") + " --robot g1 --stats --json -q");
  ASSERT_EQ(r.code, 0) << r.err;
  const json st = stats_of(r.err);
  EXPECT_EQ(st["frames_in"], 40) << st.dump();
  EXPECT_EQ(st["frames_empty"], 4);
  EXPECT_EQ(st["lines_rejected"], 0);
  EXPECT_EQ(st["limit_violations"], 0);
  EXPECT_EQ(st["velocity_violations"], 0);
  const std::vector<json> cmds = commands_of(r.out);
  EXPECT_EQ(long(cmds.size()), st["frames_out"].get<long>());
  EXPECT_GE(cmds.size(), 36u) << "empty frames are held, not dropped";
  // the wrong keypoint set for the model is a clear error
  const test::CliRun bad = test::run_stickbot("infer --input " + d.file("op") + " --input-format openpose --keypoints stick24 "
                                              "--lift-model " + d.file("lift.h5") + " --robot g1 -q");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("coco17"), std::string::npos) << bad.err;
}
// End to end (../shared): HDM05 clips of three subjects -> a dataset with virtual cameras ->
// small STONES rotation and Martinez lifting models trained in the test -> a held-out clip of
// the fourth subject streamed through `stickbot infer`: (a) its world keypoints through the
// rotation model, (b) one camera's pixels through the lifting and rotation models. Each run is
// checked against `stickbot retarget` on the ground-truth keypoints (joint tracking error) and
// for zero limit violations.
TEST(InferCli, EndToEndHeldOutHdm05ClipThroughTrainedModelsSlow) {
  STICKBOT_REQUIRE_SHARED(shared);
  test::TempDir d;
  const std::string A = shared + "/data/hdm05/amc/";
  std::string inputs;
  for (const char* c : {"HDM_bd_grabHighR_001", "HDM_bd_grabHighR_002", "HDM_bk_grabHighR_005", "HDM_bk_grabHighR_006",
                        "HDM_dg_grabHighR_011", "HDM_dg_grabHighR_012", "HDM_bd_squat1Reps_001", "HDM_bk_squat1Reps_013",
                        "HDM_dg_squat1Reps_025", "HDM_bd_rotateArmsBothBackward1Reps_001",
                        "HDM_bk_rotateArmsBothBackward1Reps_005", "HDM_dg_rotateArmsBothBackward1Reps_009",
                        "HDM_bd_elbowToKnee1RepsLelbowStart_001", "HDM_bk_elbowToKnee1RepsLelbowStart_007",
                        "HDM_dg_elbowToKnee1RepsLelbowStart_013", "HDM_mm_grabHighR_017"})
    inputs += A + c + "_120.amc ";
  const std::string ds = d.file("hdm.h5");
  test::CliRun r = test::run_stickbot("data build " + inputs + "--map acclaim --keypoints stick24 --cameras 2 --fps 30 --seed 3 -q -o " + ds);
  ASSERT_EQ(r.code, 0) << r.err;
  r = test::run_stickbot("train --config stones_fast --data " + ds + " --train-subjects bd,bk,dg --val-subjects mm --threads 1 "
                         "--epochs 30 --out " + d.file("rot") + " -q --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json rot_train = json::parse(r.out);
  r = test::run_stickbot("train --config martinez_fast --data " + ds + " --train-subjects bd,bk,dg --val-subjects mm --threads 1 "
                         "--epochs 8 --out " + d.file("lift") + " -q --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json lift_train = json::parse(r.out);

  const std::string seq = "HDM_mm_grabHighR_017_120";
  const data::Sequence s = data::read_sequence(ds, seq);
  r = test::run_stickbot("retarget --input " + ds + " --sequence " + seq + " --robot g1 --format json --out " + d.file("truth.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  const json truth = json::parse(slurp(d.file("truth.json")));
  const json& names = truth.at("joint_names");
  std::vector<size_t> arm, upper;  // shoulder, elbow (and wrist) joints: what the held-out reach moves
  for (size_t j = 0; j < names.size(); ++j) {
    const std::string n = names[j];
    if (n.find("shoulder") != std::string::npos || n.find("elbow") != std::string::npos) upper.push_back(j);
    if (n.find("shoulder") != std::string::npos || n.find("elbow") != std::string::npos || n.find("wrist") != std::string::npos)
      arm.push_back(j);
  }
  ASSERT_EQ(arm.size(), 14u);
  ASSERT_EQ(upper.size(), 8u);
  // RMS over frames and joints of infer's commands minus the ground-truth retarget (rad)
  auto tracking = [&](const std::string& out, long* n, const std::vector<size_t>& arm) {
    const std::vector<json> c = commands_of(out);
    const json& q = truth.at("joint_pos");
    EXPECT_EQ(c.size(), q.size());
    double sum = 0;
    long count = 0;
    for (size_t t = 0; t < std::min(c.size(), q.size()); ++t)
      for (size_t j : arm) {
        sum += std::pow(c[t].at("q")[j].get<double>() - q[t][j].get<double>(), 2);
        ++count;
      }
    *n = long(c.size());
    return count ? std::sqrt(sum / double(count)) : INFINITY;
  };
  // (0) world keypoints -> IK, no model: what the filter and the safety layer alone cost
  std::ofstream(d.file("world.jsonl")) << stream_of(s, 3);
  r = test::run_stickbot("infer --input " + d.file("world.jsonl") + " --keypoints stick24 --up y --fps 30 --robot g1 --stats --json -q");
  ASSERT_EQ(r.code, 0) << r.err;
  long frames0 = 0;
  const double err0 = tracking(r.out, &frames0, arm), err0_upper = tracking(r.out, &frames0, upper);
  // (a) world keypoints -> rotation model -> IK
  r = test::run_stickbot("infer --input " + d.file("world.jsonl") + " --keypoints stick24 --up y --fps 30 --robot g1 --rot-model " +
                         d.file("rot/model.h5") + " --stats --json -q");
  ASSERT_EQ(r.code, 0) << r.err;
  long frames3d = 0;
  const double err3d = tracking(r.out, &frames3d, arm), err3d_upper = tracking(r.out, &frames3d, upper);
  const json st3d = stats_of(r.err);
  // (b) camera 0's pixels -> lifting model -> rotation model -> IK
  ASSERT_FALSE(s.cameras.empty());
  std::ofstream(d.file("cams.json")) << data::cameras_to_json({s.cameras[0].camera});
  std::ofstream(d.file("pixels.jsonl")) << stream_of(s, 2, 0);
  r = test::run_stickbot("infer --input " + d.file("pixels.jsonl") + " --keypoints stick24 --dims 2 --fps 30 --robot g1 --lift-model " +
                         d.file("lift/model.h5") + " --rot-model " + d.file("rot/model.h5") + " --camera " + d.file("cams.json") +
                         " --camera-up y --stats --json -q");
  ASSERT_EQ(r.code, 0) << r.err;
  long frames2d = 0;
  const double err2d = tracking(r.out, &frames2d, arm), err2d_upper = tracking(r.out, &frames2d, upper);
  const json st2d = stats_of(r.err);
  std::fprintf(stderr,
               "e2e %s (%ld frames): rot val %.1f deg, lift val %.0f mm; joint RMS vs the ground-truth retarget, arms (shoulders "
               "+ elbows): 3D no model %.3f (%.3f) rad, 3D+rot %.3f (%.3f) rad, 2D+lift+rot %.3f (%.3f) rad; IK task error "
               "%.1f / %.1f cm; limit violations %ld / %ld; p99 %.0f / %.0f us\n",
               seq.c_str(), frames3d, rot_train.value("best_val", NAN), lift_train.value("best_val", NAN), err0, err0_upper,
               err3d, err3d_upper, err2d, err2d_upper, 100 * st3d.value("tracking_error_m_mean", NAN),
               100 * st2d.value("tracking_error_m_mean", NAN), st3d.value("limit_violations", -1L),
               st2d.value("limit_violations", -1L), st3d.value("latency_us_p99", NAN), st2d.value("latency_us_p99", NAN));
  RecordProperty("arm_rms_rad_3d_rot", std::to_string(err3d));
  RecordProperty("arm_rms_rad_2d_lift_rot", std::to_string(err2d));
  for (const json* st : {&st3d, &st2d}) {
    EXPECT_EQ(st->value("limit_violations", -1), 0);
    EXPECT_EQ(st->value("velocity_violations", -1), 0);
    EXPECT_EQ(st->value("lines_rejected", -1), 0);
    EXPECT_EQ(st->value("frames_out", -1L), long(s.frames));
  }
  EXPECT_EQ(frames3d, long(s.frames));
  EXPECT_EQ(frames2d, long(s.frames));
  EXPECT_EQ(frames0, long(s.frames));
  // Regression bounds for models this small (15 clips, 30 / 8 epochs). Measured on 2026-12-13:
  // arms 0.064 rad without a model, 0.31 with the predicted twists (STONES, 36 deg validation
  // RMSE here), 0.62 lifted from one camera (102 mm validation MPJPE; shoulders + elbows 0.73).
  EXPECT_LT(err0, 0.15);
  EXPECT_LT(err3d, 0.45);
  EXPECT_LT(err2d, 0.85);
  EXPECT_LT(err2d_upper, 0.95);
  EXPECT_LT(st3d.value("tracking_error_m_mean", 1.0), 0.12);
  EXPECT_LT(st2d.value("tracking_error_m_mean", 1.0), 0.12);
}

TEST(InferCli, CommandsAsUdpDatagrams) {
  // --out udp://127.0.0.1:PORT: one datagram per line (the header, then each command)
  test::TempDir d;
  const std::string ds = generated(d);
  const data::Sequence s = data::read_sequence(ds, data::list_sequences(ds).at(0));
  std::vector<std::string> l = lines_of(stream_of(s, 3));
  l.resize(std::min<size_t>(l.size(), 40));
  std::string text;
  for (const std::string& x : l) text += x + "\n";
  std::ofstream(d.file("s.jsonl")) << text;
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;  // any free port
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  socklen_t len = sizeof addr;
  ASSERT_EQ(::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len), 0);
  const int port = ntohs(addr.sin_port);
  const test::CliRun r = test::run_stickbot("infer --input " + d.file("s.jsonl") + " --keypoints " + s.keypoint_set +
                                            " --up y --robot g1 --out udp://127.0.0.1:" + std::to_string(port) + " -q");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  std::vector<std::string> got;
  std::vector<char> buf(65536);
  for (;;) {
    const ssize_t n = ::recv(fd, buf.data(), buf.size(), MSG_DONTWAIT);
    if (n <= 0) break;
    got.emplace_back(buf.data(), size_t(n));
  }
  ::close(fd);
  ASSERT_EQ(got.size(), l.size() + 1);
  EXPECT_EQ(json::parse(got[0])["stickbot"], "infer");
  for (size_t i = 1; i < got.size(); ++i) EXPECT_EQ(json::parse(got[i])["q"].size(), 29u);
}

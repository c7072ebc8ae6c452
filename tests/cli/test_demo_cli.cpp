// The main job end to end (`stickbot demo --quick`, well under a minute): every artefact exists
// and parses, the trajectory has one row per frame, the held-out models beat OLS, the clip was
// retargeted with predicted twists, and the videos have their frames and the sheets decode.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/common/cli_run.h"
#include "tests/common/temp_dir.h"

using namespace stickbot;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {
std::string slurp(const std::string& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
int rows(const std::string& p) {
  std::ifstream f(p);
  int n = 0;
  for (std::string l; std::getline(f, l);)
    if (!l.empty()) ++n;
  return n;
}
}  // namespace

TEST(DemoCli, QuickDemoProducesEveryArtefact) {
  test::TempDir d;
  const std::string out = d.file("demo");
  const test::CliRun r = test::run_stickbot("demo --quick --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("stickbot demo:"), std::string::npos) << r.out;
  const json s = json::parse(slurp(out + "/summary.json"));
  for (const char* task : {"rot", "lift"}) {
    const std::string html = slurp(out + "/" + task + "/report/report.html");
    EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u) << task;
    EXPECT_NE(html.find("</html>"), std::string::npos) << task;
    EXPECT_NE(html.find("<svg"), std::string::npos) << task;
    const json m = json::parse(slurp(out + "/" + task + "/report/metrics.json"));
    EXPECT_EQ(m["task"], task);
    // The keys users' scripts read (issue 5's eval --json contract).
    const std::vector<const char*> keys =
        std::string(task) == "rot"
            ? std::vector<const char*>{"subjects", "frames", "rmse_deg_mean", "r2_mean", "mplae_deg", "mse_ratio_vs_ols",
                                       "per_limb", "strata", "arm_total_twist_rmse_deg", "baselines"}
            : std::vector<const char*>{"subjects", "frames", "mpjpe_mm", "pa_mpjpe_mm", "mpjpe_ratio_vs_ols", "per_action",
                                       "baselines"};
    for (const char* k : keys) EXPECT_TRUE(m.contains(k)) << task << " metrics.json lacks " << k;
    EXPECT_GT(m["frames"].get<int>(), 0) << task;
    EXPECT_TRUE(fs::exists(out + "/" + task + "/model.h5"));
  }
  // Held-out subject, both models against the OLS baseline of the same report.
  EXPECT_GT(s["rot"]["mse_ratio_vs_ols"].get<double>(), 1.0) << s.dump(2);
  EXPECT_GT(s["lift"]["mpjpe_ratio_vs_ols"].get<double>(), 1.0) << s.dump(2);
  // The trajectory: one row per frame (unitree-csv has no header), no limit violations.
  const int frames = s["retarget"]["frames"].get<int>();
  EXPECT_GT(frames, 10);
  EXPECT_EQ(rows(out + "/retarget/trajectory_unitree.csv"), frames);
  EXPECT_EQ(rows(out + "/retarget/trajectory.csv"), frames + 1);
  const json rm = json::parse(slurp(out + "/retarget/metrics.json"));
  EXPECT_EQ(rm["limit_violations"], 0);
  EXPECT_EQ(rm["velocity_violations"], 0);
  EXPECT_EQ(s["retarget"]["twists"]["source"], "rotation model") << s.dump(2);
  EXPECT_EQ(rm["twists"], "rotation model (predicted)");
  // The pictures: listed in summary.json and on stdout; each video reopens with the frames it
  // reports (the side-by-side one: one per trajectory frame at the same rate), each sheet decodes.
  ASSERT_TRUE(s.contains("render")) << s.dump(2);
  for (const char* k : {"side_by_side", "lifting"}) {
    ASSERT_TRUE(s["render"].contains(k)) << k << "\n" << s.dump(2);
    const json& p = s["render"][k];
    const std::string mp4 = p["mp4"].get<std::string>(), png = p["png"].get<std::string>();
    EXPECT_NE(r.out.find(mp4), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(png), std::string::npos) << r.out;
    cv::VideoCapture v(mp4);
    ASSERT_TRUE(v.isOpened()) << mp4;
    EXPECT_EQ(int(v.get(cv::CAP_PROP_FRAME_COUNT)), p["frames"].get<int>()) << mp4;
    EXPECT_EQ(int(v.get(cv::CAP_PROP_FRAME_WIDTH)), p["width"].get<int>()) << mp4;
    cv::Mat f;
    int decoded = 0;
    while (v.read(f)) ++decoded;
    EXPECT_EQ(decoded, p["frames"].get<int>()) << mp4;
    const cv::Mat sheet = cv::imread(png);
    EXPECT_FALSE(sheet.empty()) << png;
    EXPECT_GT(sheet.cols, 100) << png;
  }
  EXPECT_EQ(s["render"]["side_by_side"]["frames"].get<int>(), frames);
}

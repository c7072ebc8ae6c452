// The main job end to end (`stickbot demo --quick`, about 15 s): every artefact exists and
// parses, the trajectory has one row per frame, and the held-out models beat OLS.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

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
}

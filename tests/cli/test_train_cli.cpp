// `stickbot train` / `stickbot eval` / `stickbot data generate` as a user runs them: outputs,
// --json, and exit code 2 with a one-line message for bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/common/cli_run.h"
#include "tests/common/temp_dir.h"

using namespace stickbot;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {
void expect_clear_error(const test::CliRun& r, const std::string& what) {
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("stickbot: error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}
}  // namespace

TEST(TrainCli, GenerateTrainEvalJson) {
  test::TempDir d;
  const test::CliRun g = test::run_stickbot("data generate --out " + d.file("g.h5") +
                                            " --subjects 3 --takes 1 --reps 2 --cameras 1 --fps 30");
  ASSERT_EQ(g.code, 0) << g.err;
  const test::CliRun t = test::run_stickbot("train --config stones_fast --data " + d.file("g.h5") +
                                            " --train-subjects s1,s2 --val-subjects s3 --epochs 2 --out " + d.file("run") +
                                            " --json -q");
  ASSERT_EQ(t.code, 0) << t.err;
  const json s = json::parse(t.out);
  EXPECT_EQ(s["task"], "rot");
  EXPECT_EQ(s["epochs"], 2);
  EXPECT_TRUE(fs::exists(d.file("run/model.h5")));
  const test::CliRun e = test::run_stickbot("eval --model " + d.file("run/model.h5") + " --subjects s3 --out " +
                                            d.file("report") + " --json -q");
  ASSERT_EQ(e.code, 0) << e.err;
  const json m = json::parse(e.out);
  for (const char* k : {"task", "subjects", "frames", "rmse_deg_mean", "r2_mean", "mplae_deg", "mse_ratio_vs_ols", "per_limb",
                        "strata", "arm_total_twist_rmse_deg"})
    EXPECT_TRUE(m.contains(k)) << k;
  EXPECT_TRUE(fs::exists(d.file("report/report.html")));
  EXPECT_TRUE(fs::exists(d.file("report/metrics.json")));
  // Bad input: unknown subject, a missing model, a directory for a dataset, bad flags.
  expect_clear_error(test::run_stickbot("eval --model " + d.file("run/model.h5") + " --subjects zz -q"),
                     "subject 'zz' is not in the data (available: s1, s2, s3)");
  expect_clear_error(test::run_stickbot("eval --model " + d.file("none.h5") + " --subjects s1 -q"), "none.h5");
  expect_clear_error(test::run_stickbot("train --config stones_fast --data " + d.file("g.h5") +
                                        " --train-subjects s1 --val-subjects s1 --out " + d.file("x") + " -q"),
                     "in both");
  const test::CliRun bad_flag = test::run_stickbot("train --config stones_fast --bogus");
  EXPECT_EQ(bad_flag.code, 2);
  EXPECT_FALSE(fs::exists(d.file("x/model.h5")));
}

// End to end: `stickbot render` on a generated dataset sequence beside its retargeted G1
// trajectory (the user's first picture), on a trajectory alone, on an HDM05 clip when ../shared
// is there, and bad input -> exit code 2, one line, no output files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "tests/common/cli_run.h"
#include "tests/common/paths.h"
#include "tests/common/temp_dir.h"

namespace fs = std::filesystem;
using stickbot::test::run_stickbot;

namespace {

int video_frames(const std::string& path, int* width = nullptr, int* height = nullptr) {
  cv::VideoCapture c(path);
  if (!c.isOpened()) return -1;
  if (width) *width = int(c.get(cv::CAP_PROP_FRAME_WIDTH));
  if (height) *height = int(c.get(cv::CAP_PROP_FRAME_HEIGHT));
  return int(c.get(cv::CAP_PROP_FRAME_COUNT));
}

int lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

// One small generated dataset and a G1 trajectory of one of its sequences, shared by the tests.
class RenderCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new stickbot::test::TempDir;
    const auto g = run_stickbot("data generate --out " + dir_->file("g.h5") +
                                " --subjects 1 --takes 1 --reps 1 --cameras 1 --fps 30");
    ASSERT_EQ(g.code, 0) << g.err;
    const auto r = run_stickbot("retarget --input " + dir_->file("g.h5") + " --sequence s1_squat_01 --robot g1_29dof --out " +
                                dir_->file("traj.csv") + " --format csv");
    ASSERT_EQ(r.code, 0) << r.err;
  }
  static void TearDownTestSuite() { delete dir_; }
  static stickbot::test::TempDir* dir_;
};
stickbot::test::TempDir* RenderCli::dir_ = nullptr;

}  // namespace

TEST_F(RenderCli, ClipBesideItsTrajectory) {
  stickbot::test::TempDir out;
  const auto r = run_stickbot("render " + dir_->file("g.h5") + " --sequence s1_squat_01 " + dir_->file("traj.csv") +
                              " --robot g1_29dof --out " + out.file("x.mp4") + " --png " + out.file("x.png") +
                              " --width 480 --height 270 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  int w = 0, h = 0;
  EXPECT_EQ(video_frames(out.file("x.mp4"), &w, &h), j["frames"].get<int>());
  EXPECT_GT(j["frames"].get<int>(), 30);
  EXPECT_EQ(w, 480);
  EXPECT_EQ(h, 270);
  const cv::Mat sheet = cv::imread(out.file("x.png"));
  EXPECT_EQ(sheet.cols, j["sheet_width"].get<int>());
  EXPECT_EQ(sheet.rows, j["sheet_height"].get<int>());
  EXPECT_NE(r.err.find("s1_squat_01"), std::string::npos);
}

TEST_F(RenderCli, TrajectoryAloneAndAtAnotherFrameRate) {
  stickbot::test::TempDir out;
  const auto full = run_stickbot("render " + dir_->file("traj.csv") + " --robot g1_29dof --png " + out.file("t.png") +
                                 " --width 320 --height 180 --json -q");
  ASSERT_EQ(full.code, 0) << full.err;
  EXPECT_TRUE(full.err.empty()) << full.err;
  EXPECT_TRUE(fs::exists(out.file("t.png")));
  const auto half = run_stickbot("render " + dir_->file("traj.csv") + " --robot g1_29dof --out " + out.file("t.mp4") +
                                 " --fps 15 --width 320 --height 180 --json -q");
  ASSERT_EQ(half.code, 0) << half.err;
  const int n30 = nlohmann::json::parse(full.out)["frames"].get<int>();
  const int n15 = nlohmann::json::parse(half.out)["frames"].get<int>();
  EXPECT_EQ(n15, (n30 - 1) / 2 + 1);
  EXPECT_EQ(video_frames(out.file("t.mp4")), n15);
}

TEST_F(RenderCli, BadInputExitsTwoWithOneLineAndNoFiles) {
  stickbot::test::TempDir out;
  const std::string mp4 = " --out " + out.file("x.mp4") + " --png " + out.file("x.png");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"render " + dir_->file("traj.csv") + mp4, "needs its robot"},
      {"render " + dir_->file("g.h5") + mp4, "--sequence"},
      {"render " + dir_->file("g.h5") + " --sequence nope" + mp4, "no sequence 'nope'"},
      {"render " + dir_->file("traj.csv") + " --robot nao" + mp4, "not a joint of"},
      {"render " + dir_->file("missing.bvh") + mp4, "no such file"},
      {"render " + dir_->file("g.h5") + " --sequence s1_squat_01 --out " + out.file("x.avi"), "expected a .mp4"},
      {"render " + dir_->file("g.h5") + " --sequence s1_squat_01 --out " + out.file("no/x.mp4"), "does not exist"},
      {"render " + dir_->file("g.h5") + " --sequence s1_squat_01", "--out"},
      {"render " + dir_->file("g.h5") + " --sequence s1_squat_01 --width 321" + mp4, "even"},
  };
  for (const auto& [args, expect] : cases) {
    const auto r = run_stickbot(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_EQ(lines(r.err), 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << args << "\n" << r.err;
  }
  EXPECT_TRUE(fs::is_empty(out.path()));
}

TEST(RenderCliShared, Hdm05ClipRenders) {
  STICKBOT_REQUIRE_SHARED(shared);
  const std::string amc = shared + "/data/hdm05/amc/HDM_bd_depositFloorR_001_120.amc";
  if (!fs::exists(amc)) GTEST_SKIP() << amc << " is absent";
  stickbot::test::TempDir out;
  const auto r = run_stickbot("render " + amc + " --png " + out.file("h.png") + " --width 320 --height 180 --json -q");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(cv::imread(out.file("h.png")).empty());
}

// Bad input never crashes: truncations, flipped bytes, random bytes, empty files, NaN and wrong
// value counts, generated from the real files at test time. Every parser either returns or
// throws DataError with the file name and a line or byte position.
#include <gtest/gtest.h>

#include <random>

#include "data/amc.h"
#include "data/asf.h"
#include "data/bvh.h"
#include "data/c3d.h"
#include "data/camera.h"
#include "data/error.h"
#include "data/keypoint_set.h"
#include "data/marker_tables.h"
#include "tests/common/paths.h"
#include "tests/data/test_util.h"

using namespace stickbot::data;
using stickbot::test::random_bytes;
using stickbot::test::read_text;

namespace {

// Runs f on damaged versions of `good`; returns how many were rejected. Any other exception
// type (or a crash) fails the test.
template <class F>
int damage(const std::string& good, F&& f, int variants, unsigned seed, bool expect_position = true) {
  std::mt19937 rng(seed);
  int rejected = 0;
  for (int v = 0; v < variants; ++v) {
    std::string bad = good;
    switch (v % 4) {
      case 0: bad = good.substr(0, rng() % std::max<size_t>(1, good.size())); break;       // truncated
      case 1: for (int k = 0; k < 8; ++k) bad[rng() % bad.size()] = char(rng()); break;     // flipped bytes
      case 2: bad = random_bytes(1 + rng() % 4096, rng()); break;                           // random bytes
      case 3: bad.insert(rng() % bad.size(), " nan 1e999 -- "); break;                       // junk tokens
    }
    try {
      f(bad);
    } catch (const DataError& e) {
      ++rejected;
      const std::string m = e.what();
      EXPECT_NE(m.find("bad."), std::string::npos) << m;  // names the file
      if (expect_position) {
        EXPECT_TRUE(m.find(":") != std::string::npos) << m;
      }
    }
  }
  return rejected;
}

}  // namespace

TEST(BadInput, EmptyFilesFailClearly) {
  const AcclaimSkeleton dummy;
  EXPECT_THROW(parse_bvh("bad.bvh", ""), DataError);
  EXPECT_THROW(parse_asf("bad.asf", ""), DataError);
  EXPECT_THROW(parse_c3d("bad.c3d", ""), DataError);
  EXPECT_THROW(parse_trc("bad.trc", ""), DataError);
  EXPECT_THROW(parse_motive_csv("bad.csv", ""), DataError);
  EXPECT_THROW(parse_cameras("bad.json", ""), DataError);
  EXPECT_THROW(parse_map("bad.json", ""), DataError);
  EXPECT_THROW(parse_keypoint_set("bad.json", "{}"), DataError);
  EXPECT_THROW(read_file("/nonexistent/bad.bvh"), DataError);
}

TEST(BadInput, BvhWrongChannelCountsAndNaNNameTheLine) {
  const std::string h = "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                        " End Site\n {\n  OFFSET 0 100 0\n }\n}\nMOTION\nFrames: 2\nFrame Time: 0.01\n";
  auto msg = [&](const std::string& motion) {
    try {
      parse_bvh("bad.bvh", h + motion, 0.01);
    } catch (const DataError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(msg("1 2 3 4 5 6\n1 2 3 4 5\n"), "bad.bvh:15: expected 6 values in frame 1, got 5");
  EXPECT_EQ(msg("1 2 3 4 5 6\n1 2 3 4 5 6 7\n"), "bad.bvh:15: expected 6 values in frame 1, got more");
  EXPECT_EQ(msg("1 2 3 nan 5 6\n1 2 3 4 5 6\n"), "bad.bvh:14: expected a finite number (value 4 of 6), got 'nan'");
  EXPECT_EQ(msg("1 2 3 4 5 6\n"), "bad.bvh:14: expected 2 frame lines (Frames:), got 1 (truncated file?)");
  EXPECT_EQ(msg("1 2 3 4 5 6\n1 2 3 4 5 6\n"), "accepted");
  // a frame count the file cannot hold fails before anything is allocated for it
  std::string huge = h;
  huge.replace(huge.find("Frames: 2"), 9, "Frames: 99999999");
  try {
    parse_bvh("bad.bvh", huge + "1 2 3 4 5 6\n", 0.01);
    ADD_FAILURE();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("but the file is only"), std::string::npos) << e.what();
  }
}

TEST(BadInput, AmcTruncatedAndWrongCounts) {
  STICKBOT_REQUIRE_SHARED(shared);
  const AcclaimSkeleton asf = read_asf(shared + "/data/hdm05/asf/HDM_bd.asf");
  const std::string good = read_text(shared + "/data/hdm05/amc/HDM_bd_depositFloorR_001_120.amc");
  // a frame cut in the middle of a bone line
  const size_t cut = good.find("lhumerus", good.size() / 2) + 14;
  try {
    parse_amc("bad.amc", good.substr(0, cut), asf, 120);
    ADD_FAILURE();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("expected 3 finite values for 'lhumerus'"), std::string::npos) << e.what();
  }
  // a frame missing its last bones (:FULLY-SPECIFIED)
  const size_t cut2 = good.find("\nlfemur", good.size() / 2);
  EXPECT_THROW(parse_amc("bad.amc", good.substr(0, cut2 + 1), asf, 120), DataError);
  std::string extra = good;
  extra.insert(good.find("\nrtibia ") + 1 + 7, "1 ");  // rtibia has one dof
  EXPECT_THROW(parse_amc("bad.amc", extra, asf, 120), DataError);
  const int rejected = damage(good.substr(0, 20000), [&](const std::string& b) { parse_amc("bad.amc", b, asf, 120); }, 60, 1);
  EXPECT_GT(rejected, 30);
  const std::string asf_text = read_text(shared + "/data/hdm05/asf/HDM_bd.asf");
  EXPECT_GT(damage(asf_text, [&](const std::string& b) { parse_asf("bad.asf", b); }, 60, 2), 20);
}

TEST(BadInput, BvhC3dTrcDamagedNeverCrash) {
  STICKBOT_REQUIRE_SHARED(shared);
  const std::string bvh = read_text(shared + "/data/bandai1/dataset-1_bow_active_001.bvh");
  EXPECT_GT(damage(bvh, [&](const std::string& b) { parse_bvh("bad.bvh", b); }, 80, 3), 40);
  const std::string c3d = read_text(shared + "/data/c3d/Optotrak.c3d");
  damage(c3d, [&](const std::string& b) { parse_c3d("bad.c3d", b, true); }, 80, 4);
  const C3dFile q = read_c3d(shared + "/data/c3d/Qualisys.c3d");
  MarkerTable m = c3d_markers(q);
  m.frames = 20;
  m.positions.resize(size_t(20) * m.markers());
  const std::string trc = format_trc(m);
  EXPECT_GT(damage(trc, [&](const std::string& b) { parse_trc("bad.trc", b); }, 60, 5), 30);
}

// TRC and Motive CSV: values, units, missing cells, and errors with line numbers.
#include <gtest/gtest.h>

#include <cmath>

#include "data/c3d.h"
#include "data/error.h"
#include "data/marker_tables.h"
#include "tests/common/paths.h"

using namespace stickbot::data;

namespace {
const char* kMotive =
    "Format Version,1.23,Take Name,squat,Capture Frame Rate,120.000000,Export Frame Rate,120.000000,Total Frames in Take,3,"
    "Rotation Type,Quaternion,Length Units,Millimeters,Coordinate Space,Global\n"
    "\n"
    ",Type,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Marker,Marker,Marker,Marker,Marker,Marker\n"
    ",Name,Head,Head,Head,Head,Head,Head,Head,LASI,LASI,LASI,RASI,RASI,RASI\n"
    ",ID,1,1,1,1,1,1,1,2,2,2,3,3,3\n"
    ",,Rotation,Rotation,Rotation,Rotation,Position,Position,Position,Position,Position,Position,Position,Position,Position\n"
    "Frame,Time (Seconds),X,Y,Z,W,X,Y,Z,X,Y,Z,X,Y,Z\n"
    "0,0.000000,0,0,0,1,10,1700,20,100,1000,0,-100,1000,0\n"
    "1,0.008333,0,0,0,1,11,1701,21,,,,-101,1001,1\n"
    "2,0.016667,0,0,0,1,12,1702,22,102,1002,2,-102,1002,2\n";
}

TEST(MarkerTables, MotiveCsvPositionsUnitsAndGaps) {
  const MarkerTable m = parse_motive_csv("take.csv", kMotive);
  ASSERT_EQ(m.labels, (std::vector<std::string>{"Head", "LASI", "RASI"}));
  EXPECT_EQ(m.frames, 3);
  EXPECT_DOUBLE_EQ(m.rate, 120);
  EXPECT_NEAR(m.at(0, 0).y(), 1.7, 1e-12);  // rigid-body position, mm -> m
  EXPECT_NEAR(m.at(2, 1).x(), 0.102, 1e-12);
  EXPECT_FALSE(m.at(1, 1).allFinite());      // empty cells = missing
  EXPECT_NEAR(m.missing_fraction(), 1.0 / 9, 1e-12);
}

TEST(MarkerTables, MotiveCsvErrors) {
  std::string bad = kMotive;
  bad.replace(bad.find("102,1002,2"), 3, "abc");
  try {
    parse_motive_csv("take.csv", bad);
    ADD_FAILURE();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("take.csv:10: expected a number or an empty cell for LASI"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_motive_csv("take.csv", "Frame,Time\n1,2\n"), DataError);
}

TEST(MarkerTables, TrcRoundTripOfRealMarkers) {
  STICKBOT_REQUIRE_SHARED(shared);
  const MarkerTable a = c3d_markers(read_c3d(shared + "/data/c3d/Qualisys.c3d"));
  const MarkerTable b = parse_trc("q.trc", format_trc(a));
  ASSERT_EQ(a.labels, b.labels);
  ASSERT_EQ(a.frames, b.frames);
  EXPECT_DOUBLE_EQ(a.rate, b.rate);
  for (size_t i = 0; i < a.positions.size(); ++i) {
    ASSERT_EQ(a.positions[i].allFinite(), b.positions[i].allFinite());
    if (a.positions[i].allFinite()) {
      ASSERT_LT((a.positions[i] - b.positions[i]).norm(), 1e-12);
    }
  }
}

TEST(MarkerTables, TrcHeaderAndCellErrors) {
  const std::string head =
      "PathFileType\t4\t(X/Y/Z)\tx.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n100\t100\t2\t1\tmm\n"
      "Frame#\tTime\tA\t\t\n\t\tX1\tY1\tZ1\n\n";
  const MarkerTable m = parse_trc("x.trc", head + "1\t0\t1\t2\t3\n2\t0.01\t\t\t\n");
  EXPECT_NEAR(m.at(0, 0).z(), 0.003, 1e-15);
  EXPECT_FALSE(m.at(1, 0).allFinite());
  try {
    parse_trc("x.trc", head + "1\t0\t1\t2\n");
    ADD_FAILURE();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("x.trc:7: expected 5 tab-separated cells"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_trc("x.trc", head + "1\t0\t1\t2\t3\n"), DataError);  // NumFrames says 2
}

// The stream parsers (docs/formats-stream.md): JSON Lines, CSV rows, OpenPose BODY_25 — what
// they accept, and that everything else is a counted rejection with a reason, not a crash.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "data/keypoint_set.h"
#include "infer/runtime/csv_frame_parser.h"
#include "infer/runtime/json_frame_parser.h"
#include "infer/runtime/openpose_parser.h"
#include "tests/common/alloc_counter.h"

using namespace stickbot::infer;

namespace {

ParseResult parse(const std::string& line, InputFrame& f) { return parse_json_frame(line.data(), line.data() + line.size(), f); }

InputFrame frame(int K) {
  InputFrame f;
  f.resize(K);
  return f;
}

}  // namespace

TEST(JsonFrame, Reads3dAnd2dWithConfidenceAndNulls) {
  InputFrame f = frame(3);
  ASSERT_EQ(parse(R"({"t": 1.5, "keypoints3d": [[1, 2, 3], [4, 5, 6, 0.25], null], "extra": {"a": [1, {"b": 2}]}})", f).status,
            ParseStatus::Ok);
  EXPECT_DOUBLE_EQ(f.t, 1.5);
  EXPECT_EQ(f.dims, 3);
  EXPECT_EQ(f.count, 3);
  EXPECT_DOUBLE_EQ(f.values[5], 6);
  EXPECT_DOUBLE_EQ(f.confidence[0], 1.0);
  EXPECT_DOUBLE_EQ(f.confidence[1], 0.25);
  EXPECT_DOUBLE_EQ(f.confidence[2], 0.0);
  EXPECT_TRUE(std::isnan(f.values[6]));
  ASSERT_EQ(parse(R"({"keypoints2d": [[10, 20, 0.9], [30, null], [1e3, 2e3, 1]]})", f).status, ParseStatus::Ok);
  EXPECT_EQ(f.dims, 2);
  EXPECT_TRUE(std::isnan(f.t));
  EXPECT_DOUBLE_EQ(f.values[0], 10);
  EXPECT_TRUE(std::isnan(f.values[4]));
  EXPECT_DOUBLE_EQ(f.confidence[0], 0.9);
}

TEST(JsonFrame, CountsKeypointsBeyondTheSetWithoutWritingThem) {
  InputFrame f = frame(2);
  ASSERT_EQ(parse(R"({"keypoints3d": [[1,2,3],[4,5,6],[7,8,9],[1,1,1]]})", f).status, ParseStatus::Ok);
  EXPECT_EQ(f.count, 4);  // the pipeline rejects it for its count
  EXPECT_EQ(f.values.size(), 6u);
}

TEST(JsonFrame, EmptyFramesAndBlankLines) {
  InputFrame f = frame(2);
  EXPECT_EQ(parse("   ", f).status, ParseStatus::Blank);
  ASSERT_EQ(parse(R"({"t": 2})", f).status, ParseStatus::Ok);
  EXPECT_EQ(f.count, 0);
  ASSERT_EQ(parse(R"({"t": 2, "keypoints3d": []})", f).status, ParseStatus::Ok);
  EXPECT_EQ(f.count, 0);
}

TEST(JsonFrame, MalformedLinesAreRejectedWithAReason) {
  InputFrame f = frame(2);
  for (const char* bad : {"not json", "[1, 2, 3]", "42", R"({"keypoints3d": [[1, 2]]})", R"({"keypoints3d": [[1,2,3,4,5]]})",
                          R"({"keypoints3d": [1, 2, 3]})", R"({"keypoints3d": [[[1], 2, 3]]})", R"({"keypoints3d": 5})",
                          R"({"keypoints3d": [[1,2,3]], "keypoints2d": [[1,2]]})", R"({"t": "soon"})", R"({"t": [1]})",
                          R"({"keypoints3d": [["a", 2, 3]]})", R"({"keypoints3d": [{"x": 1}]})", R"({"t": 1)",
                          R"({"t": 1} trailing)"}) {
    const ParseResult r = parse(bad, f);
    EXPECT_EQ(r.status, ParseStatus::Malformed) << bad;
    EXPECT_GT(std::string(r.reason).size(), 5u) << bad;
  }
}

TEST(JsonFrame, RandomBytesNeverCrash) {
  std::mt19937 rng(7);
  InputFrame f = frame(17);
  const std::string alphabet = "{}[],:\"0123456789.-eE nultrfakeypoints3d2";
  int ok = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string s(size_t(rng() % 80), ' ');
    for (char& c : s) c = alphabet[rng() % alphabet.size()];
    if (i % 3 == 0) s = R"({"keypoints3d": [[)" + s;
    const ParseResult r = parse(s, f);
    ok += r.status == ParseStatus::Ok;
    if (r.status != ParseStatus::Ok) {
      EXPECT_NE(r.reason, nullptr);
    }
  }
  EXPECT_LT(ok, 20000);  // most random lines are not frames
}

TEST(JsonFrame, ParsingAllocatesOnlyTheLexersSmallBuffers) {
  if (!stickbot::test::AllocCounter::available()) GTEST_SKIP() << "allocation counting unavailable (sanitizer)";
  InputFrame f = frame(24);
  std::string line = R"({"t": 0.0333333333333, "keypoints3d": [)";
  for (int k = 0; k < 24; ++k) line += std::string(k ? "," : "") + "[0.123456789012, -1.23456789012, 0.987654321098]";
  line += "]}";
  parse(line, f);
  stickbot::test::AllocCounter counter;
  for (int i = 0; i < 100; ++i) parse(line, f);
  // nlohmann's lexer: its token buffer and the parser's state stack, a handful per document,
  // independent of the number of keypoints
  EXPECT_LE(counter.count(), 100u * 12u);
}

TEST(CsvFrame, Reads3dRowsWithOrWithoutConfidenceAndSkipsAHeader) {
  CsvFrameParser p(2, 3);
  InputFrame f = frame(2);
  const std::string header = "t,a_x,a_y,a_z,b_x,b_y,b_z";
  EXPECT_EQ(p.parse(header.data(), header.data() + header.size(), f).status, ParseStatus::Blank);
  const std::string row = "0.5, 1,2,3, 4,,nan";
  ASSERT_EQ(p.parse(row.data(), row.data() + row.size(), f).status, ParseStatus::Ok);
  EXPECT_DOUBLE_EQ(f.t, 0.5);
  EXPECT_DOUBLE_EQ(f.values[2], 3);
  EXPECT_TRUE(std::isnan(f.values[4]));
  const std::string conf = "1,1,2,3,0.5,4,5,6,0.1";
  ASSERT_EQ(p.parse(conf.data(), conf.data() + conf.size(), f).status, ParseStatus::Ok);
  EXPECT_DOUBLE_EQ(f.confidence[1], 0.1);
  for (const std::string bad : {"1,2,3", "1,a,b,c,d,e,f", "1,2,3,4,5,6,7,8"})
    EXPECT_EQ(p.parse(bad.data(), bad.data() + bad.size(), f).status, ParseStatus::Malformed) << bad;
}

TEST(CsvFrame, Reads2dRows) {
  CsvFrameParser p(2, 2);
  InputFrame f = frame(2);
  const std::string row = "0.1,10,20,0.9,30,40,0.2";
  ASSERT_EQ(p.parse(row.data(), row.data() + row.size(), f).status, ParseStatus::Ok);
  EXPECT_EQ(f.dims, 2);
  EXPECT_DOUBLE_EQ(f.values[3], 30);
  EXPECT_DOUBLE_EQ(f.confidence[1], 0.2);
}

TEST(OpenPose, MapsBody25OntoCocoByLandmark) {
  const stickbot::data::KeypointSet coco = stickbot::data::load_keypoint_set("coco17");
  OpenPoseParser p(coco);
  std::string doc = R"({"version": 1.3, "people": [{"person_id": [-1], "pose_keypoints_2d": [)";
  for (int i = 0; i < 25; ++i) doc += std::string(i ? "," : "") + std::to_string(100 + i) + "," + std::to_string(200 + i) + ",0.8";
  doc += R"(], "face_keypoints_2d": []}, {"pose_keypoints_2d": [1, 2, 3]}]})";
  InputFrame f = frame(17);
  ASSERT_EQ(p.parse(doc.data(), doc.data() + doc.size(), f).status, ParseStatus::Ok);
  EXPECT_EQ(f.count, 17);
  EXPECT_EQ(f.dims, 2);
  EXPECT_DOUBLE_EQ(f.values[0], 100);                 // nose = BODY_25 0
  EXPECT_DOUBLE_EQ(f.values[5 * 3], 105);             // left_shoulder = BODY_25 5
  EXPECT_DOUBLE_EQ(f.values[6 * 3 + 1], 202);         // right_shoulder = BODY_25 2
  EXPECT_DOUBLE_EQ(f.values[16 * 3], 111);            // right_ankle = BODY_25 11
  const std::string nobody = R"({"version": 1.3, "people": []})";
  ASSERT_EQ(p.parse(nobody.data(), nobody.data() + nobody.size(), f).status, ParseStatus::Ok);
  EXPECT_EQ(f.count, 0);
  const std::string short_pose = R"({"people": [{"pose_keypoints_2d": [1, 2, 3]}]})";
  EXPECT_EQ(p.parse(short_pose.data(), short_pose.data() + short_pose.size(), f).status, ParseStatus::Malformed);
}

TEST(OpenPose, ASetWithLandmarksBody25LacksIsRefused) {
  EXPECT_THROW(OpenPoseParser(stickbot::data::load_keypoint_set("h36m17")), std::invalid_argument);
}

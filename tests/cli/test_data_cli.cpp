// End to end: `stickbot data build|info|export` as users run it, and bad input -> one line on
// stderr, exit code 2, no output file left behind.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "tests/common/cli_run.h"
#include "tests/common/paths.h"
#include "tests/common/temp_dir.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using stickbot::test::CliRun;
using stickbot::test::run_stickbot;
using stickbot::test::TempDir;

using stickbot::test::read_file;

void write(const std::string& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

// A generated BVH (no ../shared needed): hips, spine, two arms and two legs, 6 s at 60 fps.
std::string generated_bvh() {
  std::string h =
      "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "\tJOINT Chest\n\t{\n\t\tOFFSET 0 45 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\tJOINT Head\n\t\t{\n\t\t\tOFFSET 0 25 0\n\t\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n\t\t\tEnd Site\n\t\t\t{\n\t\t\t\tOFFSET 0 20 0\n\t\t\t}\n\t\t}\n";
  for (const char* s : {"L", "R"}) {
    const double x = s[0] == 'L' ? 1 : -1;
    h += std::string("\t\tJOINT Arm") + s + "\n\t\t{\n\t\t\tOFFSET " + std::to_string(18 * x) + " 15 0\n\t\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n" +
         "\t\t\tJOINT Fore" + s + "\n\t\t\t{\n\t\t\t\tOFFSET " + std::to_string(30 * x) + " 0 0\n\t\t\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n" +
         "\t\t\t\tJOINT Hand" + s + "\n\t\t\t\t{\n\t\t\t\t\tOFFSET " + std::to_string(25 * x) + " 0 0\n\t\t\t\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n" +
         "\t\t\t\t\tEnd Site\n\t\t\t\t\t{\n\t\t\t\t\t\tOFFSET " + std::to_string(18 * x) + " 0 0\n\t\t\t\t\t}\n\t\t\t\t}\n\t\t\t}\n\t\t}\n";
  }
  h += "\t}\n";
  for (const char* s : {"L", "R"}) {
    const double x = s[0] == 'L' ? 1 : -1;
    h += std::string("\tJOINT Thigh") + s + "\n\t{\n\t\tOFFSET " + std::to_string(10 * x) + " -5 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n" +
         "\t\tJOINT Shin" + s + "\n\t\t{\n\t\t\tOFFSET 0 -42 0\n\t\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n" +
         "\t\t\tJOINT Foot" + s + "\n\t\t\t{\n\t\t\t\tOFFSET 0 -40 0\n\t\t\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n" +
         "\t\t\t\tEnd Site\n\t\t\t\t{\n\t\t\t\t\tOFFSET 0 -5 15\n\t\t\t\t}\n\t\t\t}\n\t\t}\n\t}\n";
  }
  h += "}\nMOTION\nFrames: 360\nFrame Time: 0.0166667\n";
  for (int t = 0; t < 360; ++t) {
    const double s = t / 60.0;
    std::ostringstream l;
    l << 10 * s << " 95 " << 5 * s << " 0 0 " << 20 * s;  // root
    l << " 0 " << 5 * std::sin(s) << " 0 0 0 0";           // chest, head
    l << " 0 " << 40 * std::sin(2 * s) << " " << 30 * std::sin(s) << " 0 0 " << 50 + 30 * std::sin(3 * s) << " 0 0 0";  // left arm
    l << " 0 0 " << -20 * std::sin(s) << " 0 0 " << -40 << " 0 0 0";                                                      // right arm
    l << " 0 " << 30 * std::sin(2 * s) << " " << 10 * std::sin(s) << " 0 " << 20 + 20 * std::sin(2 * s) << " 0 0 0 0";  // left leg
    l << " 0 " << -30 * std::sin(2 * s) << " 0 0 " << 20 << " 0 0 0 0\n";                                                // right leg
    h += l.str();
  }
  return h;
}

const char* kMap = R"({"name": "generated", "landmarks": {
  "pelvis": {"joint": "Hips"}, "spine_mid": {"between": ["Hips", "Chest"]}, "neck": {"joint": "Head"}, "head_top": {"joint": "Head_end"},
  "shoulder_l": {"joint": "ArmL"}, "elbow_l": {"joint": "ForeL"}, "wrist_l": {"joint": "HandL"}, "hand_l": {"between": ["HandL", "HandL_end"]},
  "hand_tip_l": {"joint": "HandL_end"}, "thumb_l": {"joint": "HandL", "offset": [0.05, 0, 0.04]},
  "shoulder_r": {"joint": "ArmR"}, "elbow_r": {"joint": "ForeR"}, "wrist_r": {"joint": "HandR"}, "hand_r": {"between": ["HandR", "HandR_end"]},
  "hand_tip_r": {"joint": "HandR_end"}, "thumb_r": {"joint": "HandR", "offset": [-0.05, 0, 0.04]},
  "hip_l": {"joint": "ThighL"}, "knee_l": {"joint": "ShinL"}, "ankle_l": {"joint": "FootL"}, "foot_tip_l": {"joint": "FootL_end"},
  "hip_r": {"joint": "ThighR"}, "knee_r": {"joint": "ShinR"}, "ankle_r": {"joint": "FootR"}, "foot_tip_r": {"joint": "FootR_end"}},
 "limbs": {
  "upperarm_l": {"segment": "ArmL", "parent": "Chest", "from": "ArmL", "to": "ForeL"},
  "upperarm_r": {"segment": "ArmR", "parent": "Chest", "from": "ArmR", "to": "ForeR"},
  "forearm_l": {"segment": "ForeL", "parent": "ArmL", "from": "ForeL", "to": "HandL"},
  "forearm_r": {"segment": "ForeR", "parent": "ArmR", "from": "ForeR", "to": "HandR"},
  "thigh_l": {"segment": "ThighL", "parent": "Hips", "from": "ThighL", "to": "ShinL"},
  "thigh_r": {"segment": "ThighR", "parent": "Hips", "from": "ThighR", "to": "ShinR"},
  "shank_l": {"segment": "ShinL", "parent": "ThighL", "from": "ShinL", "to": "FootL"},
  "shank_r": {"segment": "ShinR", "parent": "ThighR", "from": "ShinR", "to": "FootR"}}})";

bool no_leftovers(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().string().find(".tmp-") != std::string::npos) return false;
  return true;
}

void expect_one_line_error(const CliRun& r, const std::string& must_contain) {
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("stickbot: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(must_contain), std::string::npos) << r.err;
  size_t lines = 0;
  for (char c : r.err) lines += c == '\n';
  EXPECT_EQ(lines, 1u) << r.err;
}

}  // namespace

TEST(DataCli, BuildInfoExportOnGeneratedBvh) {
  TempDir tmp;
  write(tmp.file("s1_wave_01.bvh"), generated_bvh());
  write(tmp.file("s2_wave_01.bvh"), generated_bvh());
  write(tmp.file("map.json"), kMap);
  const std::string ds = tmp.file("ds.h5");
  CliRun r = run_stickbot("data build " + tmp.file("s1_wave_01.bvh") + " " + tmp.file("s2_wave_01.bvh") + " --map " + tmp.file("map.json") +
                       " --keypoints stick24 --cameras 2 --fps 30 --units cm --subject-from '^(s[0-9]+)_' --action-from '_([a-z]+)_' --out " + ds);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;  // logs go to stderr
  EXPECT_NE(r.err.find("data build ["), std::string::npos) << r.err;  // the progress bar
  r = run_stickbot("data info " + ds + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["sequences"], 2);
  EXPECT_EQ(j["frames"], 2 * 180);
  EXPECT_DOUBLE_EQ(j["fps"].get<double>(), 30);
  EXPECT_EQ(j["subjects"]["s1"]["frames"], 180);
  EXPECT_EQ(j["actions"]["wave"]["sequences"], 2);
  EXPECT_EQ(j["keypoints"], 24);
  EXPECT_TRUE(j["labels"].contains("forearm_l"));
  r = run_stickbot("data info " + ds);
  EXPECT_NE(r.out.find("2 sequences"), std::string::npos) << r.out;
  r = run_stickbot("data export " + ds + " --format npz --subjects s2 --out " + tmp.file("s2.npz"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(tmp.file("s2.npz")));
  r = run_stickbot("data export " + ds + " --format csv --out " + tmp.file("all.csv"));
  EXPECT_EQ(r.code, 0) << r.err;
  const std::string csv = read_file(tmp.file("all.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 360);
  r = run_stickbot("data export " + ds + " --format bvh --sequence s1_wave_01 --bvh-units cm --out " + tmp.file("back.bvh"));
  EXPECT_EQ(r.code, 0) << r.err;
  r = run_stickbot("data info " + tmp.file("back.bvh") + " --json --units cm");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["frames"], 180);
  // errors of the interface: unknown subject, unknown joint in a map (with the available names)
  r = run_stickbot("data export " + ds + " --format npz --subjects nobody --out " + tmp.file("x.npz"));
  expect_one_line_error(r, "no subject 'nobody'");
  EXPECT_FALSE(fs::exists(tmp.file("x.npz")));
  std::string bad_map = kMap;
  bad_map.replace(bad_map.find("\"ShinL\"}"), 7, "\"Knee\"");
  write(tmp.file("bad_map.json"), bad_map);
  r = run_stickbot("data build " + tmp.file("s1_wave_01.bvh") + " --map " + tmp.file("bad_map.json") + " --units cm --out " + tmp.file("y.h5"));
  expect_one_line_error(r, "unknown joint 'Knee'");
  EXPECT_NE(r.err.find("available: Hips, Chest"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp.file("y.h5")));
  EXPECT_TRUE(no_leftovers(tmp.path()));
}

TEST(DataCli, MarkerTableWithKeypointLabelsAndRealCameras) {
  TempDir tmp;
  // a TRC whose marker labels are the stick24 names: --map none
  const char* names[24] = {"SpineBase", "SpineMid", "SpineShoulder", "ShoulderLeft", "ElbowLeft", "WristLeft", "HandLeft", "ShoulderRight",
                           "ElbowRight", "WristRight", "HandRight", "HipLeft", "KneeLeft", "AnkleLeft", "HipRight", "KneeRight",
                           "AnkleRight", "HeadTop", "HandTipLeft", "ThumbLeft", "HandTipRight", "ThumbRight", "FootLeft", "FootRight"};
  std::ostringstream t;
  t << "PathFileType\t4\t(X/Y/Z)\tk.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n50\t50\t100\t24\tmm\nFrame#\tTime";
  for (const char* n : names) t << "\t" << n << "\t\t";
  t << "\n\t\n\n";
  for (int f = 0; f < 100; ++f) {
    t << f + 1 << "\t" << f / 50.0;
    for (int k = 0; k < 24; ++k) {
      const double side = std::string(names[k]).find("Left") != std::string::npos ? 1 : std::string(names[k]).find("Right") != std::string::npos ? -1 : 0;
      if (k == 5 && f >= 40 && f < 44) {  // a 4-frame gap in the left wrist
        t << "\t\t\t";
        continue;
      }
      t << "\t" << 150 * side + 10 * std::sin(0.1 * f + k) << "\t" << 1000 + 30 * k << "\t" << 5 * f;
    }
    t << "\n";
  }
  write(tmp.file("k.trc"), t.str());
  // one real camera, T in the recording's unit (mm), 3 m in front of the subject
  write(tmp.file("cams.json"), R"({"cameras": [{"name": "front", "R": [[-1,0,0],[0,-1,0],[0,0,1]], "T": [0, 1200, -3000],
      "f": [1000, 1000], "c": [500, 500], "k": [0, 0, 0], "p": [0, 0], "width": 1000, "height": 1000}]})");
  CliRun r = run_stickbot("data build " + tmp.file("k.trc") + " --map none --keypoints stick24 --camera-file " + tmp.file("cams.json") +
                              " --out " + tmp.file("k.h5"));
  ASSERT_EQ(r.code, 0) << r.err;
  r = run_stickbot("data info " + tmp.file("k.h5") + " --json");
  const json j = json::parse(r.out);
  EXPECT_EQ(j["frames"], 100);
  EXPECT_DOUBLE_EQ(j["fps"].get<double>(), 50);
  EXPECT_EQ(j["cameras_per_sequence"], 1);
  r = run_stickbot("data export " + tmp.file("k.h5") + " --format csv --out " + tmp.file("k.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream csv(read_file(tmp.file("k.csv")));
  std::string head, row;
  std::getline(csv, head);
  for (int i = 0; i <= 41; ++i) std::getline(csv, row);  // frame 41: inside the filled gap
  EXPECT_EQ(head.substr(0, 51), "sequence,subject,action,frame,time,SpineBase_x,Spin");
  // the gap is filled: no empty keypoint cell (the label cells are empty: markers have no labels)
  std::vector<std::string> cells;
  {
    std::istringstream rs(row);
    for (std::string cell; std::getline(rs, cell, ',');) cells.push_back(cell);
  }
  ASSERT_GE(cells.size(), 5u + 72u) << row;
  for (size_t i = 5; i < 5 + 72; ++i) EXPECT_FALSE(cells[i].empty()) << "cell " << i << " of " << row;
  // --map none needs the labels to be the keypoint names
  r = run_stickbot("data build " + tmp.file("k.trc") + " --map none --keypoints h36m17 --out " + tmp.file("h.h5"));
  expect_one_line_error(r, "unknown marker 'Hip'");
  EXPECT_TRUE(no_leftovers(tmp.path()));
}

TEST(DataCli, BadInputGivesOneLineAndExitCode2) {
  TempDir tmp;
  const std::string good = generated_bvh();
  struct Case {
    std::string name, bytes, expect;
  };
  std::string wrong_count = good;
  wrong_count.replace(wrong_count.find("\n", wrong_count.find("Frame Time")) + 1, 2, "");  // drop a value of frame 0
  std::string nan = good;
  nan.replace(nan.find(" 95 "), 4, " nan ");
  std::mt19937 rng(9);
  std::string random(3000, '\0');
  for (auto& c : random) c = char(rng());
  const std::vector<Case> cases = {
      {"truncated.bvh", good.substr(0, good.size() / 2), "truncated.bvh:"},
      {"wrongcount.bvh", wrong_count, "wrongcount.bvh:"},
      {"nan.bvh", nan, "expected a finite number"},
      {"empty.bvh", "", "empty.bvh:"},
      {"random.bvh", random, "random.bvh:"},
      {"random.c3d", random, "random.c3d: byte"},
      {"empty.c3d", "", "empty.c3d: byte 0"},
      {"random.trc", random, "random.trc:"},
      {"random.csv", random, "random.csv:"},
  };
  write(tmp.file("map.json"), kMap);
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    write(tmp.file(c.name), c.bytes);
    const std::string out = tmp.file(c.name + ".h5");
    expect_one_line_error(run_stickbot("data build " + tmp.file(c.name) + " --map " + tmp.file("map.json") + " --units cm --out " + out), c.expect);
    EXPECT_FALSE(fs::exists(out));
    expect_one_line_error(run_stickbot("data info " + tmp.file(c.name) + " --units cm"), c.expect);
  }
  // a good file next to a bad one: still nothing written
  write(tmp.file("good.bvh"), good);
  const CliRun r = run_stickbot("data build " + tmp.file("good.bvh") + " " + tmp.file("truncated.bvh") + " --map " + tmp.file("map.json") +
                             " --units cm --out " + tmp.file("mixed.h5"));
  expect_one_line_error(r, "truncated.bvh");
  EXPECT_FALSE(fs::exists(tmp.file("mixed.h5")));
  write(tmp.file("junk.h5"), "\x89HDF\r\n\x1a\njunk junk");
  expect_one_line_error(run_stickbot("data info " + tmp.file("junk.h5")), "junk.h5");
  expect_one_line_error(run_stickbot("data info " + tmp.file("missing.bvh")), "missing.bvh: no such file");
  expect_one_line_error(run_stickbot("data build " + tmp.file("good.bvh") + " --map nonexistent --out " + tmp.file("z.h5")), "cannot find maps 'nonexistent'");
  EXPECT_TRUE(no_leftovers(tmp.path()));
}

TEST(DataCli, RealRecordingsDescribeThemselves) {
  STICKBOT_REQUIRE_SHARED(shared);
  TempDir tmp;
  CliRun r = run_stickbot("data info " + shared + "/data/c3d/Qualisys.c3d --json");
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_EQ(j["points"], 55);
  EXPECT_EQ(j["labels"].size(), 55u);
  EXPECT_EQ(j["frames"], 340);
  EXPECT_DOUBLE_EQ(j["rate"].get<double>(), 200);
  EXPECT_EQ(j["analogs"], 69);
  EXPECT_DOUBLE_EQ(j["analog_rate"].get<double>(), 2000);
  r = run_stickbot("data info " + shared + "/data/bandai1/dataset-1_bow_active_001.bvh --json");
  ASSERT_EQ(r.code, 0) << r.err;
  j = json::parse(r.out);
  EXPECT_EQ(j["joints"], 27);
  EXPECT_EQ(j["frames"], 128);
  EXPECT_NEAR(j["fps"].get<double>(), 30, 0.01);
  EXPECT_NE(r.err.find("guessed cm"), std::string::npos) << r.err;  // the unit guess warns... on stderr
  // AMC: the skeleton is found in ../asf, the rate in the _120 suffix
  r = run_stickbot("data info " + shared + "/data/hdm05/amc/HDM_bd_depositFloorR_001_120.amc --json");
  ASSERT_EQ(r.code, 0) << r.err;
  j = json::parse(r.out);
  EXPECT_EQ(j["frames"], 301);
  EXPECT_DOUBLE_EQ(j["fps"].get<double>(), 120);
  EXPECT_EQ(j["joints"], 38);
  // sibling asf/ folder: HDM_bd.asf is a prefix of the AMC name; a renamed AMC has no rate suffix
  fs::create_directories(fs::path(tmp.path()) / "take" / "asf");
  fs::copy_file(shared + "/data/hdm05/asf/HDM_bd.asf", fs::path(tmp.path()) / "take" / "asf" / "HDM_bd.asf");
  fs::copy_file(shared + "/data/hdm05/amc/HDM_bd_depositFloorR_001_120.amc", fs::path(tmp.path()) / "take" / "HDM_bd_clip.amc");
  r = run_stickbot("data info " + (fs::path(tmp.path()) / "take" / "HDM_bd_clip.amc").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_DOUBLE_EQ(json::parse(r.out)["fps"].get<double>(), 120);
  EXPECT_NE(r.err.find("assuming 120"), std::string::npos) << r.err;
  r = run_stickbot("data build " + (fs::path(tmp.path()) / "take").string() + " --fps 30 --out " + tmp.file("t.h5"));  // --map auto: acclaim
  ASSERT_EQ(r.code, 0) << r.err;
  r = run_stickbot("data info " + tmp.file("t.h5") + " --json");
  j = json::parse(r.out);
  EXPECT_EQ(j["subjects"].begin().key(), "bd");
  EXPECT_EQ(j["frames"], 76);
  r = run_stickbot("data export " + shared + "/data/hdm05/amc/HDM_bd_depositFloorR_001_120.amc --format bvh --out " + tmp.file("a.bvh"));
  EXPECT_EQ(r.code, 0) << r.err;
  r = run_stickbot("data build " + shared + "/data/c3d/Optotrak.c3d --map none --out " + tmp.file("o.h5"));
  expect_one_line_error(r, "Optotrak.c3d: byte 28640: expected point and analog data for 1149 frames");
}

// The sequence pipeline and the HDF5 dataset: write -> read back identical; a failed write leaves
// no file; the documented layout reads from Python (h5py) and the npz export loads in numpy.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "data/build.h"
#include "data/dataset.h"
#include "data/error.h"
#include "data/export.h"
#include "data/info.h"
#include "data/npz.h"
#include "data/sequence.h"
#include "tests/common/paths.h"
#include "tests/data/test_util.h"

namespace fs = std::filesystem;
using namespace stickbot::data;

namespace {

// A small walking-ish body: generated, so the test runs without ../shared. This is the same path
// a motion generator takes (skeleton + motion -> make_sequence -> DatasetWriter).
SkeletalClip generated_clip(int frames, double fps) {
  SkeletalClip c;
  auto add = [&](const char* n, const char* p, Eigen::Vector3d off) {
    c.skeleton.joints.push_back({n, p ? c.skeleton.find(p) : -1, off});
  };
  add("root", nullptr, {0, 0, 0});
  add("chest", "root", {0, 0.45, 0});
  add("head", "chest", {0, 0.25, 0});
  add("lsho", "chest", {0.18, 0.15, 0});
  add("lelb", "lsho", {0.3, 0, 0});
  add("lwri", "lelb", {0.25, 0, 0});
  add("lhand", "lwri", {0.08, 0, 0});
  add("rsho", "chest", {-0.18, 0.15, 0});
  add("relb", "rsho", {-0.3, 0, 0});
  add("rwri", "relb", {-0.25, 0, 0});
  add("rhand", "rwri", {-0.08, 0, 0});
  add("lhip", "root", {0.1, -0.05, 0});
  add("lkne", "lhip", {0, -0.42, 0});
  add("lank", "lkne", {0, -0.4, 0});
  add("rhip", "root", {-0.1, -0.05, 0});
  add("rkne", "rhip", {0, -0.42, 0});
  add("rank", "rkne", {0, -0.4, 0});
  c.motion.fps = fps;
  c.motion.resize(frames, c.skeleton.size());
  for (int t = 0; t < frames; ++t) {
    const double s = t / fps;
    c.motion.root_translation[t] = Eigen::Vector3d(0.3 * s, 0.95, 0.1 * s);
    c.motion.at(t, 0) = Eigen::AngleAxisd(0.2 * s, Eigen::Vector3d::UnitY());
    c.motion.at(t, c.skeleton.find("lsho")) = Eigen::AngleAxisd(0.8 * std::sin(s), Eigen::Vector3d::UnitX());
    c.motion.at(t, c.skeleton.find("lelb")) = Eigen::AngleAxisd(0.6 + 0.4 * std::sin(2 * s), Eigen::Vector3d::UnitY());
    c.motion.at(t, c.skeleton.find("lhip")) = Eigen::AngleAxisd(0.5 * std::sin(3 * s), Eigen::Vector3d::UnitX());
    c.motion.at(t, c.skeleton.find("lkne")) = Eigen::AngleAxisd(0.3 + 0.3 * std::sin(3 * s), Eigen::Vector3d::UnitX());
  }
  return c;
}

SequenceOptions generated_options() {
  SequenceOptions o;
  o.set = parse_keypoint_set("toy_set.json", R"({"name": "toy5", "keypoints": [
      {"name": "Pelvis", "landmark": "pelvis"}, {"name": "LHip", "landmark": "hip_l"}, {"name": "RHip", "landmark": "hip_r"},
      {"name": "LHand", "landmark": "hand_l"}, {"name": "Head", "landmark": "head"}],
      "frame": {"origin": "Pelvis", "left": "LHip", "right": "RHip"}})");
  o.map = parse_map("toy_map.json", R"({"name": "toy", "landmarks": {
      "pelvis": {"joint": "root"}, "hip_l": {"joint": "lhip"}, "hip_r": {"joint": "rhip"},
      "hand_l": {"between": ["lwri", "lhand"], "t": 0.5}, "head": {"joint": "head", "offset": [0, 0.1, 0]}},
      "limbs": {
      "upperarm_l": {"segment": "lsho", "parent": "chest", "from": "lsho", "to": "lelb"},
      "upperarm_r": {"segment": "rsho", "parent": "chest", "from": "rsho", "to": "relb"},
      "forearm_l": {"segment": "lelb", "parent": "lsho", "from": "lelb", "to": "lwri"},
      "forearm_r": {"segment": "relb", "parent": "rsho", "from": "relb", "to": "rwri"},
      "thigh_l": {"segment": "lhip", "parent": "root", "from": "lhip", "to": "lkne"},
      "thigh_r": {"segment": "rhip", "parent": "root", "from": "rhip", "to": "rkne"},
      "shank_l": {"segment": "lkne", "parent": "lhip", "from": "lkne", "to": "lank"},
      "shank_r": {"segment": "rkne", "parent": "rhip", "from": "rkne", "to": "rank"}}})");
  o.fps = 30;
  o.virtual_cameras.count = 3;
  o.seed = 5;
  return o;
}

bool have_python(const char* module) {
  if (!fs::exists("/usr/bin/python3")) return false;
  return std::system((std::string("/usr/bin/python3 -c 'import ") + module + "' 2>/dev/null").c_str()) == 0;
}

}  // namespace

TEST(Sequence, GeneratedMotionThroughThePipeline) {
  const SkeletalClip clip = generated_clip(240, 120);
  SequenceMeta meta{"walk_01", "s1", "walk", "generated", "generator", "y"};
  const Sequence s = make_sequence(clip, generated_options(), meta);
  EXPECT_EQ(s.frames, 60);
  EXPECT_DOUBLE_EQ(s.fps, 30);
  EXPECT_EQ(s.K(), 5);
  ASSERT_EQ(s.cameras.size(), 3u);
  ASSERT_TRUE(s.has_labels);
  // the head keypoint is 0.35 m above the chest's parent chain at rest: check frame 0 directly
  EXPECT_NEAR(s.keypoints3d[4 * 3 + 1] - s.keypoints3d[0 * 3 + 1], 0.45 + 0.25 + 0.1, 1e-6);
  // root-relative keypoints: the pelvis sits at the origin
  for (int t = 0; t < s.frames; ++t) EXPECT_LT(std::abs(s.keypoints3d_root[size_t(t) * 15]), 1e-6);
  // the left shoulder turns about x, which is the upper arm's own axis: a pure twist of 0.8 sin(s)
  for (int t = 0; t < s.frames; ++t) EXPECT_NEAR(s.twist[size_t(t) * 8], 0.8 * std::sin(t / 30.0), 1e-5) << t;
  // the elbow flexion label equals the elbow joint angle
  for (int t = 0; t < s.frames; ++t) EXPECT_NEAR(s.flexion[size_t(t) * 4], 0.6 + 0.4 * std::sin(2 * t / 30.0), 1e-5);
  // every camera sees the body in front of it
  for (const auto& c : s.cameras)
    for (size_t i = 0; i < c.keypoints3d_cam.size(); i += 3) EXPECT_GT(c.keypoints3d_cam[i + 2], 1.0);
}

// A clip that walks 12 m passes its virtual cameras (3-5 m from its mean pelvis): the frames a
// camera does not see have no 2D, and the sequence says so and what to change.
TEST(Sequence, CamerasTheClipWalksPastAreReported) {
  SequenceMeta meta{"walk_01", "s1", "walk", "generated", "generator", "y"};
  const Sequence slow = make_sequence(generated_clip(240, 120), generated_options(), meta);
  for (const std::string& w : slow.warnings) EXPECT_EQ(w.find("does not see"), std::string::npos) << w;
  SkeletalClip fast = generated_clip(480, 120);
  for (int t = 0; t < fast.motion.frames; ++t) fast.motion.root_translation[t] = Eigen::Vector3d(3.0 * t / 120.0, 0.95, 0);
  const Sequence s = make_sequence(fast, generated_options(), meta);
  std::string warning;
  for (const std::string& w : s.warnings)
    if (w.find("does not see the whole person") != std::string::npos) warning = w;
  ASSERT_FALSE(warning.empty());
  EXPECT_NE(warning.find("--camera-distance"), std::string::npos) << warning;
  EXPECT_NE(warning.find("frames of 120"), std::string::npos) << warning;
  int missing = 0;
  for (const auto& c : s.cameras)
    for (float v : c.keypoints2d) missing += !std::isfinite(v);
  EXPECT_GT(missing, 0);
}

TEST(Dataset, WriteReadBackAndAtomicity) {
  stickbot::test::TempDir tmp;
  const SequenceOptions o = generated_options();
  const Sequence a = make_sequence(generated_clip(240, 120), o, {"walk_01", "s1", "walk", "gen", "generator", "y"});
  const Sequence b = make_sequence(generated_clip(120, 120), o, {"walk_02", "s2", "walk", "gen", "generator", "y"});
  const std::string path = tmp.file("ds.h5");
  {
    DatasetWriter w(path);
    w.add(a);
    w.add(b);
    EXPECT_THROW(w.add(a), DataError);  // names are unique
    EXPECT_FALSE(fs::exists(path));     // nothing visible before close()
    w.close();
  }
  ASSERT_TRUE(fs::exists(path));
  EXPECT_EQ(list_sequences(path), (std::vector<std::string>{"walk_01", "walk_02"}));
  const Sequence r = read_sequence(path, "walk_01");
  EXPECT_EQ(r.meta.subject, "s1");
  EXPECT_EQ(r.frames, a.frames);
  EXPECT_EQ(r.keypoints3d, a.keypoints3d);
  EXPECT_EQ(r.twist, a.twist);
  EXPECT_EQ(r.twist_mask, a.twist_mask);
  EXPECT_EQ(r.segment_rot6d, a.segment_rot6d);
  ASSERT_EQ(r.cameras.size(), 3u);
  EXPECT_EQ(r.cameras[1].keypoints2d, a.cameras[1].keypoints2d);
  EXPECT_LT((r.cameras[1].camera.R - a.cameras[1].camera.R).norm(), 1e-15);
  ASSERT_TRUE(r.has_motion);
  EXPECT_EQ(r.motion.frames, 60);
  const auto info = dataset_info(path);
  EXPECT_EQ(info["sequences"], 2);
  EXPECT_EQ(info["frames"], a.frames + b.frames);
  EXPECT_EQ(info["subjects"]["s2"]["frames"], b.frames);
  EXPECT_EQ(info["actions"]["walk"]["sequences"], 2);
  EXPECT_TRUE(info["labels"]["shank_r"]["constant"].get<bool>());
  // an exception before close(): no file, no temp file
  const std::string failed = tmp.file("failed.h5");
  try {
    DatasetWriter w(failed);
    w.add(a);
    throw DataError("simulated failure");
  } catch (const DataError&) {
  }
  EXPECT_FALSE(fs::exists(failed));
  for (const auto& e : fs::directory_iterator(tmp.path())) EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
  EXPECT_THROW(read_sequence(path, "nope"), DataError);
  stickbot::test::write_text(tmp.file("junk.h5"), "\x89HDF\r\n\x1a\n garbage");
  EXPECT_THROW(list_sequences(tmp.file("junk.h5")), DataError);
}

TEST(Dataset, PythonReadsTheDocumentedLayoutAndTheNpz) {
  if (!have_python("numpy")) GTEST_SKIP() << "python3 with numpy is absent";
  stickbot::test::TempDir tmp;
  const SequenceOptions o = generated_options();
  const Sequence a = make_sequence(generated_clip(240, 120), o, {"walk_01", "s1", "walk", "gen", "generator", "y"});
  DatasetWriter w(tmp.file("ds.h5"));
  w.add(a);
  w.close();
  ExportOptions e;
  e.format = "npz";
  export_data(tmp.file("ds.h5"), tmp.file("ds.npz"), e);
  const std::string script = tmp.file("check.py");
  stickbot::test::write_text(script,
                             "import sys, numpy as np\n"
                             "d = np.load(sys.argv[1])\n"
                             "assert d['keypoints3d'].shape == (60, 5, 3), d['keypoints3d'].shape\n"
                             "assert d['keypoints3d'].dtype == np.float32\n"
                             "assert d['twist'].shape == (60, 8) and d['twist_mask'].dtype == np.uint8\n"
                             "assert d['keypoints2d'].shape == (60, 3, 5, 2)\n"
                             "assert d['cam_R'].shape == (1, 3, 3, 3)\n"
                             "assert list(d['keypoint_names']) == ['Pelvis', 'LHip', 'RHip', 'LHand', 'Head']\n"
                             "assert list(d['limb_names'])[4] == 'thigh_l'\n"
                             "assert abs(float(d['flexion'][0, 0]) - 0.6) < 1e-5\n"
                             "if len(sys.argv) > 2:\n"
                             "    import h5py\n"
                             "    f = h5py.File(sys.argv[2], 'r')\n"
                             "    assert f.attrs['format'] == 'stickbot-dataset'\n"
                             "    g = f['sequences/walk_01']\n"
                             "    assert g.attrs['subject'] == 's1' and g.attrs['fps'] == 30\n"
                             "    assert g['keypoints3d'].shape == (60, 5, 3)\n"
                             "    assert np.array_equal(g['keypoints3d'][:], d['keypoints3d'])\n"
                             "    c = g['cameras/cam0']\n"
                             "    R, T = c['R'][:], c['T'][:]\n"
                             "    X = g['keypoints3d'][10]\n"
                             "    Xc = (R @ (X - T).T).T\n"
                             "    assert np.allclose(Xc, c['keypoints3d_cam'][10], atol=1e-5)\n"
                             "    assert list(f.attrs['limb_names'])[0] == 'upperarm_l'\n"
                             "print('ok')\n");
  std::string cmd = "/usr/bin/python3 " + script + " " + tmp.file("ds.npz");
  if (have_python("h5py")) cmd += " " + tmp.file("ds.h5");
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

TEST(Npz, ZipStructureAndCrc) {
  EXPECT_EQ(crc32("123456789", 9), 0xCBF43926u);  // the CRC-32 check value
  NpzWriter w;
  w.add("a", std::vector<float>{1, 2, 3, 4, 5, 6}, {2, 3});
  const std::string z = w.bytes();
  EXPECT_EQ(z.substr(0, 4), std::string("PK\x03\x04", 4));
  EXPECT_NE(z.find("\x93NUMPY"), std::string::npos);
  EXPECT_NE(z.find("'shape': (2, 3)"), std::string::npos);
  EXPECT_EQ(z.substr(z.size() - 22, 4), std::string("PK\x05\x06", 4));
  EXPECT_THROW(w.add("b", std::vector<float>{1, 2}, {3}), DataError);
}

TEST(Build, SubjectsAndActionsFromNames) {
  EXPECT_EQ(subject_action("x/HDM_bd_depositFloorR_001_120.amc", "", ""), std::make_pair(std::string("bd"), std::string("depositFloorR")));
  EXPECT_EQ(subject_action("86_01.amc", "", ""), std::make_pair(std::string("86"), std::string("01")));
  EXPECT_EQ(subject_action("dataset-1_bow_active_001.bvh", "", "_([a-z-]+)_[a-z-]+_\\d+$"),
            std::make_pair(std::string("unknown"), std::string("bow")));
  EXPECT_EQ(subject_action("S9_Walking.trc", "^(S[0-9]+)_", "_(.+)$"), std::make_pair(std::string("S9"), std::string("Walking")));
  EXPECT_THROW(subject_action("a.bvh", "(", ""), DataError);
}

TEST(Build, Hdm05SubsetWithManifestAndDefaults) {
  STICKBOT_REQUIRE_SHARED(shared);
  stickbot::test::TempDir tmp;
  BuildOptions o;
  o.sequence.set = load_keypoint_set("stick24");
  o.sequence.map = load_map("acclaim");
  o.sequence.fps = 30;
  o.progress = false;
  const std::string amc = shared + "/data/hdm05/amc/";
  const std::vector<std::string> in = {amc + "HDM_bk_depositFloorR_007_120.amc", amc + "HDM_mm_squat1Reps_037_120.amc"};
  for (const auto& f : in) ASSERT_TRUE(fs::exists(f)) << f;
  const BuildReport r = build_dataset(in, tmp.file("ds.h5"), o);
  EXPECT_EQ(r.sequences, 2);
  const Sequence s = read_sequence(tmp.file("ds.h5"), "HDM_bk_depositFloorR_007_120");
  EXPECT_EQ(s.meta.subject, "bk");
  EXPECT_EQ(s.meta.action, "depositFloorR");
  EXPECT_DOUBLE_EQ(s.source_fps, 120);
  EXPECT_GT(s.jumps.limbs[5].flips_repaired, 0);  // the thigh_r flip of actor bk is found and repaired
  o.manifest = shared + "/data/hdm05/manifest.csv";
  o.subject_regex = "HDM_(b)";  // the manifest wins over regexes
  build_dataset({in[0]}, tmp.file("m.h5"), o);
  EXPECT_EQ(read_sequence(tmp.file("m.h5"), "HDM_bk_depositFloorR_007_120", false, false).meta.subject, "bk");
}

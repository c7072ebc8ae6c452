// Keypoint sets and maps (data in models/): names, order, resolution against the real skeletons,
// errors that list the available names, and plausible anatomy on real frames.
#include <gtest/gtest.h>

#include "data/amc.h"
#include "data/asf.h"
#include "data/bvh.h"
#include "data/error.h"
#include "data/fk.h"
#include "data/keypoint_set.h"
#include "tests/common/paths.h"

using namespace stickbot::data;

TEST(KeypointSets, NamesAndOrder) {
  const KeypointSet h = load_keypoint_set("h36m17");
  EXPECT_EQ(h.names(), (std::vector<std::string>{"Hip", "RHip", "RKnee", "RFoot", "LHip", "LKnee", "LFoot", "Spine", "Thorax", "Neck",
                                                 "Head", "LShoulder", "LElbow", "LWrist", "RShoulder", "RElbow", "RWrist"}));
  const KeypointSet s = load_keypoint_set("stick24");
  EXPECT_EQ(s.size(), 24);
  EXPECT_EQ(s.keypoints[s.find("HeadTop")].landmark, "head_top");
  EXPECT_EQ(s.mirror[s.find("ThumbLeft")], s.find("ThumbRight"));
  const KeypointSet c = load_keypoint_set("coco17");
  EXPECT_EQ(c.size(), 17);
  EXPECT_EQ(c.keypoints[0].name, "nose");
  EXPECT_EQ(c.keypoints[16].name, "right_ankle");
  const KeypointSet b = load_keypoint_set("blazepose33");
  EXPECT_EQ(b.size(), 27);
  EXPECT_EQ(b.keypoints[b.find("left_heel")].index, 29);
  EXPECT_EQ(b.keypoints.back().index, 32);
  try {
    load_keypoint_set("nope");
    ADD_FAILURE();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("available: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("stick24"), std::string::npos) << e.what();
  }
}

TEST(KeypointSets, UnknownJointListsTheAvailableOnes) {
  Skeleton s;
  s.joints = {{"root", -1, {0, 0, 0}}, {"a", 0, {0, 1, 0}}};
  const SkeletonMap m = parse_map("m.json", R"({"name": "m", "landmarks": {"pelvis": {"joint": "hips"}}})");
  KeypointSet k = parse_keypoint_set("k.json", R"({"name": "k", "keypoints": [{"name": "P", "landmark": "pelvis"}]})");
  try {
    resolve_keypoints(k, m, s);
    ADD_FAILURE();
  } catch (const DataError& e) {
    EXPECT_EQ(std::string(e.what()), "unknown joint 'hips' in m.json (landmark pelvis); available: root, a");
  }
  k = parse_keypoint_set("k.json", R"({"name": "k", "keypoints": [{"name": "Q", "landmark": "elbow"}]})");
  EXPECT_THROW(resolve_keypoints(k, m, s), DataError);  // the map has no such landmark
}

TEST(KeypointSets, EverySetResolvesOnHdm05AndBandaiWithPlausibleAnatomy) {
  STICKBOT_REQUIRE_SHARED(shared);
  const AcclaimSkeleton asf = read_asf(shared + "/data/hdm05/asf/HDM_dg.asf");
  const SkeletalClip hdm = read_amc(shared + "/data/hdm05/amc/HDM_dg_squat1Reps_025_120.amc", asf, 120);
  const SkeletalClip ban = bvh_to_clip(read_bvh(shared + "/data/bandai1/dataset-1_bow_normal_001.bvh"));
  for (const auto& [clip, map] : {std::make_pair(&hdm, load_map("acclaim")), std::make_pair(&ban, load_map("bandai"))}) {
    const Poses p = forward_kinematics(clip->skeleton, clip->motion);
    for (const char* set_name : {"stick24", "h36m17", "coco17", "blazepose33"}) {
      const KeypointSet set = load_keypoint_set(set_name);
      std::vector<Eigen::Vector3d> kp;
      keypoints_from_poses(p, resolve_keypoints(set, map, clip->skeleton), kp);
      ASSERT_EQ(kp.size(), size_t(p.frames) * set.size());
      if (std::string(set_name) != "stick24") continue;
      auto at = [&](const char* n) { return kp[set.find(n)]; };  // frame 0: standing
      SCOPED_TRACE(map.name);
      EXPECT_GT(at("HeadTop").y() - at("SpineBase").y(), 0.5);
      EXPECT_LT(at("HeadTop").y() - at("SpineBase").y(), 0.9);
      EXPECT_LT(at("FootLeft").y(), at("KneeLeft").y() - 0.3);
      EXPECT_GT(at("HipLeft").x(), at("HipRight").x());  // both sources: left = +X at frame 0
      EXPECT_GT((at("HandTipLeft") - at("ElbowLeft")).norm(), (at("WristLeft") - at("ElbowLeft")).norm());
      EXPECT_GT((at("ThumbLeft") - at("WristLeft")).norm(), 0.03);
      EXPECT_LT((at("ThumbLeft") - at("WristLeft")).norm(), 0.2);
    }
  }
}

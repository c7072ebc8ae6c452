// No allocation in per-frame hot loops: FK, keypoints and labels allocate nothing once their
// outputs are sized, so the count does not grow with the number of frames.
#include <gtest/gtest.h>

#include "data/fk.h"
#include "data/keypoint_set.h"
#include "data/labels.h"
#include "tests/common/alloc_counter.h"

using namespace stickbot::data;
using stickbot::test::AllocCounter;

namespace {

Skeleton chain_body() {
  Skeleton s;
  const char* names[] = {"root", "lsho", "lelb", "lwri", "rsho", "relb", "rwri", "lhip", "lkne", "lank", "rhip", "rkne", "rank", "chest"};
  const int parents[] = {-1, 13, 1, 2, 13, 4, 5, 0, 7, 8, 0, 10, 11, 0};
  const double off[][3] = {{0, 0, 0}, {0.2, 0, 0}, {0.3, 0, 0}, {0.25, 0, 0}, {-0.2, 0, 0}, {-0.3, 0, 0}, {-0.25, 0, 0},
                           {0.1, 0, 0}, {0, -0.4, 0}, {0, -0.4, 0}, {-0.1, 0, 0}, {0, -0.4, 0}, {0, -0.4, 0}, {0, 0.5, 0}};
  // topological order: chest (13) must precede the arms; build in an order that satisfies it
  const int order[] = {0, 13, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  std::vector<int> index(14);
  for (int i = 0; i < 14; ++i) index[order[i]] = i;
  for (int i : order) s.joints.push_back({names[i], parents[i] < 0 ? -1 : index[parents[i]], Eigen::Vector3d(off[i][0], off[i][1], off[i][2])});
  s.validate();
  return s;
}

size_t allocations(const Skeleton& s, const SkeletonMap& map, int frames) {
  Motion m;
  m.fps = 100;
  m.resize(frames, s.size());
  for (int t = 0; t < frames; ++t)
    for (int j = 0; j < s.size(); ++j) m.at(t, j) = Eigen::AngleAxisd(0.01 * t + 0.1 * j, Eigen::Vector3d(1, 0.5, 0.2).normalized());
  const LabelSetup setup = setup_labels(s, map);
  Poses p;
  Labels L;
  forward_kinematics(s, m, p);  // size the outputs
  compute_labels(setup, p, TwistMethod::SwingTwist, L);
  AllocCounter c;
  for (int rep = 0; rep < 3; ++rep) {
    forward_kinematics(s, m, p);
    compute_labels(setup, p, TwistMethod::SwingTwist, L);
  }
  return c.count();
}

}  // namespace

TEST(HotLoops, FkAndLabelsDoNotAllocatePerFrame) {
  if (!AllocCounter::available()) GTEST_SKIP() << "allocation counting is unavailable under AddressSanitizer";
  const Skeleton s = chain_body();
  const SkeletonMap map = parse_map("m.json", R"({"name": "m", "landmarks": {}, "limbs": {
    "upperarm_l": {"segment": "lsho", "parent": "chest", "from": "lsho", "to": "lelb"},
    "upperarm_r": {"segment": "rsho", "parent": "chest", "from": "rsho", "to": "relb"},
    "forearm_l": {"segment": "lelb", "parent": "lsho", "from": "lelb", "to": "lwri"},
    "forearm_r": {"segment": "relb", "parent": "rsho", "from": "relb", "to": "rwri"},
    "thigh_l": {"segment": "lhip", "parent": "root", "from": "lkne", "to": "lank"},
    "thigh_r": {"segment": "rhip", "parent": "root", "from": "rkne", "to": "rank"},
    "shank_l": {"segment": "lkne", "parent": "lhip", "from": "lkne", "to": "lank"},
    "shank_r": {"segment": "rkne", "parent": "rhip", "from": "rkne", "to": "rank"}}})");
  const size_t small = allocations(s, map, 10), big = allocations(s, map, 5000);
  EXPECT_EQ(small, big) << "allocations grow with the frame count";
  EXPECT_LE(big, 12u);  // a few per call (index tables, the labels' mask reset), none per frame
}

// Foot contacts in the Retargeter: the lift debounce, split (heel/toe) feet, and a flat foot when
// it stands alone. The human is the G1's own standing pose (its mapped points), so every contact
// is down until a test raises a keypoint.
#include <gtest/gtest.h>

#include "infer/kinematics/forward_kinematics.h"
#include "infer/retarget/retargeter.h"
#include "infer/robot/robot_library.h"
#include "tests/common/paths.h"

using namespace stickbot::infer;

namespace {

struct Standing {
  RobotModel model = load_robot("g1", true);
  RetargetMap map;
  std::vector<std::string> names;
  std::vector<Eigen::Vector3d> pose;  // names order

  explicit Standing(double debounce_s) {
    map = load_map_file(stickbot::test::fixture("../../models/retarget/g1_29dof.map.json"));
    map.bind(model);
    map.lift_debounce_s = debounce_s;
    RobotData d(model);
    forward_kinematics(model, d, Pose{}, map_rest_configuration(model, map));
    double zmin = 1e9;
    for (const auto& c : map.contacts)
      for (const auto& s : c.sole) zmin = std::min(zmin, d.link_pose[c.link_index].act(s).z());
    Pose base;
    base.p.z() = -zmin;
    forward_kinematics(model, d, base, map_rest_configuration(model, map));
    names.push_back(map.root_human);
    pose.push_back(d.link_pose[map.root_link_index].act(map.root_offset));
    for (const auto& p : map.positions) {
      names.push_back(p.human);
      pose.push_back(d.link_pose[p.link_index].act(p.offset));
    }
  }
  int kp(const std::string& n) const { return int(std::find(names.begin(), names.end(), n) - names.begin()); }
  // contact index of the map's part on `link` whose keypoint is `human`
  int contact(const std::string& human) const {
    for (size_t c = 0; c < map.contacts.size(); ++c)
      if (map.contacts[c].human.size() == 1 && map.contacts[c].human[0] == human) return int(c);
    return -1;
  }
};

// Runs frames; `lift(t, k)` edits frame t's keypoints. Returns per frame the contact flags.
template <class Lift>
std::vector<std::vector<char>> run(Standing& s, int frames, Lift lift) {
  Retargeter r(s.model, s.map, s.names, {}, 30);
  r.calibrate(s.pose.data());
  IkState state = r.initial_state();
  std::vector<std::vector<char>> flags;
  for (int t = 0; t < frames; ++t) {
    std::vector<Eigen::Vector3d> k = s.pose;
    lift(t, k);
    r.step(k.data(), nullptr, state);
    flags.emplace_back();
    for (const auto& c : r.tasks().contacts) flags.back().push_back(c.in_contact);
  }
  return flags;
}

}  // namespace

TEST(RetargetContacts, TheG1MapSplitsEachFootIntoHeelAndToe) {
  Standing s(0.1);
  ASSERT_EQ(s.map.contacts.size(), 4u);
  ASSERT_GE(s.contact("l_ankle"), 0);
  ASSERT_GE(s.contact("l_toe"), 0);
  EXPECT_EQ(s.map.contacts[s.contact("l_ankle")].link_index, s.map.contacts[s.contact("l_toe")].link_index);
  EXPECT_NE(s.map.contacts[s.contact("l_ankle")].link_index, s.map.contacts[s.contact("r_ankle")].link_index);
}

// A foot raised for one frame (a flicker) stays a robot contact with a 0.1 s debounce; raised for
// six frames it lifts after the debounce (3 frames at 30 fps), and at once without one.
TEST(RetargetContacts, DebounceKeepsAFootDownThroughAFlickerButNotThroughAStep) {
  auto raise_left = [](Standing& s, int from, int to) {
    return [&s, from, to](int t, std::vector<Eigen::Vector3d>& k) {
      if (t < from || t >= to) return;
      k[s.kp("l_ankle")].z() += 0.08;
      k[s.kp("l_toe")].z() += 0.08;
    };
  };
  for (double debounce : {0.1, 0.0}) {
    Standing s(debounce);
    const int heel = s.contact("l_ankle");
    const auto flicker = run(s, 8, raise_left(s, 3, 4));
    const auto step = run(s, 12, raise_left(s, 3, 9));
    for (int t = 0; t < 8; ++t)
      EXPECT_EQ(flicker[t][heel], debounce > 0 || t != 3) << "debounce " << debounce << " frame " << t;
    for (int t = 0; t < 12; ++t) {
      const bool up = debounce > 0 ? t >= 6 && t < 9 : t >= 3 && t < 9;
      EXPECT_EQ(step[t][heel], !up) << "debounce " << debounce << " frame " << t;
    }
  }
}

// Both feet down, the left heel raised (toe still down): the left heel part lifts, its toe part
// stays. The same heel raised while the right foot is in the air: the left foot stands alone,
// so it is flat (both parts down) — a toe edge alone is no polygon for the CoM.
TEST(RetargetContacts, ARaisedHeelLiftsItsPartUnlessTheFootStandsAlone) {
  Standing s(0.0);
  const int lh = s.contact("l_ankle"), lt = s.contact("l_toe"), rh = s.contact("r_ankle"), rt = s.contact("r_toe");
  const auto heel = run(s, 6, [&](int t, std::vector<Eigen::Vector3d>& k) {
    if (t >= 2) k[s.kp("l_ankle")].z() += 0.06;
  });
  EXPECT_FALSE(heel[4][lh]);
  EXPECT_TRUE(heel[4][lt]);
  EXPECT_TRUE(heel[4][rh] && heel[4][rt]);
  const auto alone = run(s, 6, [&](int t, std::vector<Eigen::Vector3d>& k) {
    if (t < 2) return;
    k[s.kp("l_ankle")].z() += 0.06;
    k[s.kp("r_ankle")].z() += 0.10;
    k[s.kp("r_toe")].z() += 0.10;
  });
  EXPECT_TRUE(alone[4][lh] && alone[4][lt]);
  EXPECT_FALSE(alone[4][rh] || alone[4][rt]);
}

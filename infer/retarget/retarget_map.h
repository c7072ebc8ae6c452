// infer/retarget/retarget_map.h — how human keypoints drive one robot (JSON, schema in
// docs/formats-retarget-map.md).
//
// A map names, for one robot:
//   positions   human keypoint -> point on a robot link (link frame offset, m), weight
//   directions  human vector (keypoint a -> b, optionally made orthogonal to another vector; or,
//               for a direction naming a limb "twist" when the input has twists and lacks a or
//               b, the limb's rebuilt reference perpendicular, infer/retarget/limb_twist.h)
//               -> unit axis on a robot link, weight
//   contacts    robot foot links with their sole corners and the human keypoints of that foot
//   root        the human keypoint that drives the floating base (pelvis)
//   locked joints, posture targets and weight, scaling mode, balance and IK settings
// parse_map() checks the JSON's shape; bind() checks every link/joint against a RobotModel.
// Errors: std::invalid_argument "FILE: positions[3].link: 'x' is not a link of robot 'g1'".
#pragma once

#include <algorithm>

#include <Eigen/Core>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "infer/robot/robot_model.h"

namespace stickbot::infer {

enum class Scaling { PerLimb, Height, ShoulderWidth, None };
Scaling parse_scaling(const std::string& s);  // "per_limb" | "height" | "shoulder_width" | "none"
const char* scaling_name(Scaling s);

struct MapPosition {
  std::string human, link, parent;  // parent: human keypoint this one hangs from for per-limb scaling ("" = canonical)
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  double weight = 1;
  bool optional = false;  // skipped when the input lacks the keypoint
  // "pelvis" or "chest": the keypoint is rigid on that human body frame (hips on the pelvis,
  // shoulders on the chest): its target is the parent's target plus the robot's own rest offset
  // turned by the human frame's rotation since calibration, so a rigid robot part can meet it.
  std::string rigid;
  int link_index = -1;     // after bind()
};

struct MapDirection {
  std::string name, link;
  std::string from, to;                // human vector from -> to
  std::string ortho_from, ortho_to;    // optional: remove the component along this vector
  std::string twist;                   // optional: limb twist name in the input
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // link frame
  double weight = 1;
  bool optional = false;
  int link_index = -1;
};

struct MapContact {
  std::string link;
  std::vector<std::string> human;      // keypoints of that foot (lowest decides contact)
  std::vector<Eigen::Vector3d> sole;   // link frame
  int link_index = -1;
};

struct RetargetMap {
  std::string source;  // file
  std::string robot;   // informational
  bool floating_base = true;
  Scaling scaling = Scaling::PerLimb;
  std::string root_human = "pelvis", root_link;
  Eigen::Vector3d root_offset = Eigen::Vector3d::Zero();
  double root_weight = 1;
  std::vector<MapPosition> positions;
  std::vector<MapDirection> directions;
  std::vector<MapContact> contacts;
  // Two different contacts that are parts of one foot (heel and toe on the same link).
  bool same_foot(size_t a, size_t b) const { return a != b && contacts[a].link_index == contacts[b].link_index; }
  std::vector<std::string> locked;
  std::map<std::string, double> posture;  // joint -> value (rad/m); others 0 clamped into limits
  double posture_weight = 1e-3;
  bool balance = false;
  bool inscribed_circle = false;
  double balance_margin = 0.01;
  double balance_weight = 1e3;   // CoM pull when outside (contacts: 1e6, keypoints ~1)
  double contact_height = 0.03;   // m above the foot keypoint's lowest height (human scale)
  double contact_speed = 0.35;    // m/s horizontal
  // > 0: a foot the human puts down is anchored where the human's (scaled) foot is: the robot's
  // sole as it is, moved horizontally towards the foot target by at most this distance (m), so
  // a foot that lagged in the swing lands near the human's foot instead of being held behind it
  // for the whole stance (0: anchored where the robot's foot is).
  double touchdown_distance = 0;
  // A robot foot in contact lifts only once the human's foot has been up for longer than this (s):
  // the contact rule flickers on noisy mocap feet, and each flicker drops a support.
  double lift_debounce_s = 0;
  // Floating base: lower/raise the root so the calibration frame's scaled feet stand on the
  // floor (infer/retarget/human_scaler.h).
  bool calibrate_feet = true;
  double temporal_weight = 1e-3;
  double damping = 1e-4;
  int iterations = 4;
  double base_speed = 0;      // m/s of the floating base per world axis, 0: unbounded (IkSettings)
  double base_turn_rate = 0;  // rad/s, likewise
  int root_link_index = -1;

  // Checks names against the robot, fills the *_index fields; throws on unknown links/joints.
  void bind(const RobotModel& model);
  nlohmann::json to_json() const;
};

RetargetMap parse_map(const nlohmann::json& j, const std::string& source);
RetargetMap load_map_file(const std::string& path);

// The first position of a bound map on contact c's link that is one of the contact's foot
// keypoints and passes accept(i) (its foot target: touchdown anchoring, feet calibration); -1
// when there is none.
template <class Accept>
int contact_position(const RetargetMap& map, size_t c, Accept accept) {
  const MapContact& mc = map.contacts[c];
  for (size_t i = 0; i < map.positions.size(); ++i)
    if (map.positions[i].link_index == mc.link_index &&
        std::find(mc.human.begin(), mc.human.end(), map.positions[i].human) != mc.human.end() && accept(int(i)))
      return int(i);
  return -1;
}

// The canonical parent of a canonical keypoint name for per-limb scaling ("" for the root or
// unknown names).
std::string canonical_parent(const std::string& keypoint);

}  // namespace stickbot::infer

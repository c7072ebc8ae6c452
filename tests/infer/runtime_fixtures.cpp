#include "tests/infer/runtime_fixtures.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "data/keypoint_set.h"
#include "infer/robot/urdf_loader.h"
#include "nn/model_io.h"
#include "nn/network.h"
#include "train/config.h"

namespace stickbot::test {

namespace {

// A 15-joint humanoid: pelvis (floating) -> waist yaw -> torso -> 2 x (shoulder pitch, roll,
// elbow); pelvis -> 2 x (hip pitch, roll, knee, ankle). Velocity limits low (3 rad/s) so the
// safety layer has work to do.
const char* kToyHumanoid = R"(<?xml version="1.0"?>
<robot name="toy_humanoid">
  <link name="pelvis"><inertial><mass value="5"/><origin xyz="0 0 0"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="torso"><inertial><mass value="8"/><origin xyz="0 0 0.2"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="waist_yaw" type="revolute"><parent link="pelvis"/><child link="torso"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="50" velocity="3"/></joint>
  ARMS
  LEGS
</robot>)";

std::string arm(const std::string& s, double y) {
  const std::string Y = std::to_string(y);
  return "<link name=\"" + s + "_upper\"><inertial><mass value=\"1\"/><origin xyz=\"0 0 -0.1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>"
         "<link name=\"" + s + "_shoulder\"/>"
         "<link name=\"" + s + "_fore\"><inertial><mass value=\"0.5\"/><origin xyz=\"0 0 -0.1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>"
         "<link name=\"" + s + "_hand\"/>"
         "<joint name=\"" + s + "_shoulder_pitch\" type=\"revolute\"><parent link=\"torso\"/><child link=\"" + s + "_shoulder\"/><origin xyz=\"0 " + Y + " 0.3\"/><axis xyz=\"0 1 0\"/><limit lower=\"-3\" upper=\"1.5\" effort=\"20\" velocity=\"3\"/></joint>"
         "<joint name=\"" + s + "_shoulder_roll\" type=\"revolute\"><parent link=\"" + s + "_shoulder\"/><child link=\"" + s + "_upper\"/><origin xyz=\"0 0 0\"/><axis xyz=\"1 0 0\"/><limit lower=\"-1.5\" upper=\"1.5\" effort=\"20\" velocity=\"3\"/></joint>"
         "<joint name=\"" + s + "_elbow\" type=\"revolute\"><parent link=\"" + s + "_upper\"/><child link=\"" + s + "_fore\"/><origin xyz=\"0 0 -0.22\"/><axis xyz=\"0 1 0\"/><limit lower=\"-2.5\" upper=\"0\" effort=\"20\" velocity=\"3\"/></joint>"
         "<joint name=\"" + s + "_wrist\" type=\"fixed\"><parent link=\"" + s + "_fore\"/><child link=\"" + s + "_hand\"/><origin xyz=\"0 0 -0.2\"/></joint>";
}

std::string leg(const std::string& s, double y) {
  const std::string Y = std::to_string(y);
  return "<link name=\"" + s + "_hip\"/>"
         "<link name=\"" + s + "_thigh\"><inertial><mass value=\"2\"/><origin xyz=\"0 0 -0.15\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>"
         "<link name=\"" + s + "_shank\"><inertial><mass value=\"1.5\"/><origin xyz=\"0 0 -0.15\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>"
         "<link name=\"" + s + "_foot\"><inertial><mass value=\"0.5\"/><origin xyz=\"0.03 0 -0.03\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>"
         "<joint name=\"" + s + "_hip_pitch\" type=\"revolute\"><parent link=\"pelvis\"/><child link=\"" + s + "_hip\"/><origin xyz=\"0 " + Y + " -0.05\"/><axis xyz=\"0 1 0\"/><limit lower=\"-2\" upper=\"2\" effort=\"50\" velocity=\"3\"/></joint>"
         "<joint name=\"" + s + "_hip_roll\" type=\"revolute\"><parent link=\"" + s + "_hip\"/><child link=\"" + s + "_thigh\"/><origin xyz=\"0 0 0\"/><axis xyz=\"1 0 0\"/><limit lower=\"-0.5\" upper=\"0.5\" effort=\"50\" velocity=\"3\"/></joint>"
         "<joint name=\"" + s + "_knee\" type=\"revolute\"><parent link=\"" + s + "_thigh\"/><child link=\"" + s + "_shank\"/><origin xyz=\"0 0 -0.3\"/><axis xyz=\"0 1 0\"/><limit lower=\"0\" upper=\"2.5\" effort=\"50\" velocity=\"3\"/></joint>"
         "<joint name=\"" + s + "_ankle\" type=\"revolute\"><parent link=\"" + s + "_shank\"/><child link=\"" + s + "_foot\"/><origin xyz=\"0 0 -0.3\"/><axis xyz=\"0 1 0\"/><limit lower=\"-0.8\" upper=\"0.8\" effort=\"30\" velocity=\"3\"/></joint>";
}

const char* kToyMap = R"({
  "robot": "toy_humanoid", "floating_base": true, "scaling": "per_limb",
  "root": {"human": "pelvis", "link": "pelvis"},
  "positions": [
    {"human": "chest", "link": "torso", "offset": [0, 0, 0.3], "weight": 0.5},
    {"human": "l_shoulder", "link": "l_upper", "weight": 0.5, "rigid": "chest"},
    {"human": "r_shoulder", "link": "r_upper", "weight": 0.5, "rigid": "chest"},
    {"human": "l_elbow", "link": "l_fore"}, {"human": "r_elbow", "link": "r_fore"},
    {"human": "l_wrist", "link": "l_hand"}, {"human": "r_wrist", "link": "r_hand"},
    {"human": "l_hip", "link": "l_thigh", "weight": 0.5, "rigid": "pelvis"},
    {"human": "r_hip", "link": "r_thigh", "weight": 0.5, "rigid": "pelvis"},
    {"human": "l_knee", "link": "l_shank"}, {"human": "r_knee", "link": "r_shank"},
    {"human": "l_ankle", "link": "l_foot"}, {"human": "r_ankle", "link": "r_foot"}
  ],
  "directions": [{"name": "pelvis_lateral", "link": "pelvis", "human": ["r_hip", "l_hip"], "axis": [0, 1, 0], "weight": 0.3}],
  "ik": {"iterations": 3}
})";

}  // namespace

infer::RobotModel toy_humanoid() {
  std::string xml = kToyHumanoid;
  xml.replace(xml.find("ARMS"), 4, arm("l", 0.18) + arm("r", -0.18));
  xml.replace(xml.find("LEGS"), 4, leg("l", 0.09) + leg("r", -0.09));
  return infer::load_urdf_string(xml, "toy_humanoid", {true});
}

infer::RetargetMap toy_humanoid_map(const infer::RobotModel& model) {
  infer::RetargetMap m = infer::parse_map(nlohmann::json::parse(kToyMap), "toy_humanoid.map.json");
  m.bind(model);
  return m;
}

std::vector<Eigen::Vector3d> stick24_pose(int t, int still) {
  const double s = t < still ? 0.0 : (t - still) / 30.0;
  const double a = 0.6 - 0.6 * std::cos(2.0 * s);     // arm swing, rad
  const double dz = -0.08 * (0.5 - 0.5 * std::cos(1.3 * s));  // bobbing down, m
  const double knee = 0.35 * (0.5 - 0.5 * std::cos(1.3 * s));
  auto arm = [&](double side, double len) { return Eigen::Vector3d(len * std::sin(a), side * 0.18, 1.40 + dz - len * std::cos(a)); };
  std::vector<Eigen::Vector3d> p(24);
  p[0] = {0, 0, 0.95 + dz};                 // SpineBase
  p[1] = {0, 0, 1.15 + dz};                 // SpineMid
  p[2] = {0, 0, 1.42 + dz};                 // SpineShoulder
  p[17] = {0, 0, 1.72 + dz};                // HeadTop
  for (int side = 0; side < 2; ++side) {
    const double sg = side == 0 ? 1.0 : -1.0;
    const int o = side == 0 ? 3 : 7;        // Shoulder, Elbow, Wrist, Hand
    p[o] = {0, sg * 0.18, 1.40 + dz};
    p[o + 1] = arm(sg, 0.28);
    p[o + 2] = arm(sg, 0.53);
    p[o + 3] = arm(sg, 0.61);
    p[side == 0 ? 18 : 20] = arm(sg, 0.68);  // HandTip
    p[side == 0 ? 19 : 21] = arm(sg, 0.58) + Eigen::Vector3d(0.04, 0, 0);  // Thumb
    const int h = side == 0 ? 11 : 14;      // Hip, Knee, Ankle
    p[h] = {0, sg * 0.09, 0.90 + dz};
    p[h + 1] = {0.01 + 0.2 * std::sin(knee), sg * 0.09, 0.50 + dz * 0.5};
    p[h + 2] = {0, sg * 0.09, 0.08};
    p[side == 0 ? 22 : 23] = {0.14, sg * 0.09, 0.02};  // Foot (tip)
  }
  return p;
}

void set_frame(const std::vector<Eigen::Vector3d>& pose, double t, infer::InputFrame& f) {
  if (f.capacity() != int(pose.size())) f.resize(int(pose.size()));
  f.clear();
  f.t = t;
  f.dims = 3;
  f.count = int(pose.size());
  for (size_t k = 0; k < pose.size(); ++k)
    for (int d = 0; d < 3; ++d) f.values[k * 3 + size_t(d)] = pose[k][d];
}

infer::InputFrame stick24_frame(int t, int still) {
  infer::InputFrame f;
  f.resize(24);
  set_frame(stick24_pose(t, still), t / 30.0, f);
  return f;
}

std::string stick24_jsonl(int frames) {
  std::string s;
  for (int t = 0; t < frames; ++t) {
    nlohmann::json row = nlohmann::json::array();
    for (const auto& p : stick24_pose(t)) row.push_back({p.x(), p.y(), p.z()});
    s += nlohmann::json({{"t", t / 30.0}, {"keypoints3d", row}}).dump() + "\n";
  }
  return s;
}

std::string write_model(const TempDir& dir, const std::string& name, const std::string& task, const std::string& set_name,
                        int window, const std::string& architecture, int inputs, int outputs, uint64_t seed,
                        double output_std, const nlohmann::json& config) {
  nlohmann::json arch = nlohmann::json::parse(architecture);
  nn::Network<float> net(arch, seed);
  const data::KeypointSet set = data::load_keypoint_set(set_name);
  nlohmann::json cfg = {{"task", task}, {"window", window}, {"network", arch}};
  if (task == "lift") cfg["normalise_outputs"] = true;
  cfg.update(config);
  nlohmann::json meta = {{"task", task}, {"window", window}, {"keypoint_set", set.name}, {"config", cfg},
                         {"root", set.origin}};
  if (cfg.value("test_flip", false)) meta["mirror_cx"] = 640.0;
  nn::ArrayMap a;
  a["input_mean"] = nn::Mat<double>::Zero(inputs, 1);
  a["input_std"] = nn::Mat<double>::Constant(inputs, 1, task == "rot" ? 0.3 : 300.0);
  a["input_keep"] = nn::Mat<double>::Ones(inputs, 1);
  if (task == "lift") {
    a["output_mean"] = nn::Mat<double>::Zero(outputs, 1);
    a["output_std"] = nn::Mat<double>::Constant(outputs, 1, output_std);
  }
  const std::string path = dir.file(name);
  nn::save_model(path, net, meta, a);
  return path;
}

}  // namespace stickbot::test

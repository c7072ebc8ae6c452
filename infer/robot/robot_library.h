// infer/robot/robot_library.h — robot names -> files.
//
// resolve_robot(spec): spec is a URDF path, or a name of a robot authored in models/robots
// (g1 = g1_29dof, g1_23dof, h1, nao, pepper); its default map is models/retarget/<name>.map.json
// when present. The models folder is the source tree's unless STICKBOT_MODELS names another.
// Errors: std::invalid_argument listing the known names.
#pragma once

#include <string>
#include <vector>

namespace stickbot::infer {

struct RobotSpec {
  std::string name;      // canonical name or the file stem
  std::string urdf;      // path
  std::string map;       // default map path, "" if none
};

std::string models_dir();
std::vector<std::string> known_robots();
RobotSpec resolve_robot(const std::string& spec);

}  // namespace stickbot::infer

#include "infer/robot/urdf_loader.h"

namespace stickbot::infer {

// resolve_robot + load_urdf_file.
inline RobotModel load_robot(const std::string& spec, bool floating_base) {
  return load_urdf_file(resolve_robot(spec).urdf, {floating_base});
}

}  // namespace stickbot::infer

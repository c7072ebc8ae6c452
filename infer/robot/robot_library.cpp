#include "infer/robot/robot_library.h"

#include <cstdlib>
#include <filesystem>
#include <map>
#include <stdexcept>

namespace stickbot::infer {

namespace fs = std::filesystem;

std::string models_dir() {
  if (const char* e = std::getenv("STICKBOT_MODELS")) return e;
  return STICKBOT_MODELS_DIR;
}

std::vector<std::string> known_robots() { return {"g1", "g1_29dof", "g1_23dof", "h1", "nao", "pepper"}; }

RobotSpec resolve_robot(const std::string& spec) {
  static const std::map<std::string, std::string> alias = {{"g1", "g1_29dof"}, {"unitree_g1", "g1_29dof"},
                                                            {"unitree_h1", "h1"}};
  RobotSpec r;
  if (spec.size() > 5 && spec.substr(spec.size() - 5) == ".urdf") {
    if (!fs::exists(spec)) throw std::invalid_argument(spec + ": no such URDF file");
    r.urdf = spec;
    r.name = fs::path(spec).stem().string();
    return r;
  }
  auto it = alias.find(spec);
  r.name = it == alias.end() ? spec : it->second;
  r.urdf = models_dir() + "/robots/" + r.name + ".urdf";
  if (!fs::exists(r.urdf)) {
    std::string names;
    for (const auto& n : known_robots()) names += (names.empty() ? "" : ", ") + n;
    throw std::invalid_argument("robot '" + spec + "': not a .urdf file and not a known robot (" + names + ")");
  }
  const std::string map = models_dir() + "/retarget/" + r.name + ".map.json";
  if (fs::exists(map)) r.map = map;
  return r;
}

}  // namespace stickbot::infer

#include "infer/runtime/robot_setup.h"

#include <stdexcept>

#include "infer/retarget/auto_map.h"
#include "infer/robot/robot_library.h"

namespace stickbot::infer {

RobotSetup load_robot_setup(const std::string& robot, const std::string& map_path, bool use_auto_map) {
  const RobotSpec spec = resolve_robot(robot);
  RobotSetup s;
  if (use_auto_map) {
    if (!map_path.empty()) throw std::invalid_argument("--map and --auto-map exclude each other");
    const RobotModel probe = load_urdf_file(spec.urdf, {false});
    s.map = auto_map(probe, detect_limbs(probe));
    s.map_source = "auto";
  } else {
    s.map_source = map_path.empty() ? spec.map : map_path;
    if (s.map_source.empty())
      throw std::invalid_argument("robot '" + robot + "' has no default map in models/retarget: pass --map FILE or --auto-map");
    s.map = load_map_file(s.map_source);
  }
  s.model = load_urdf_file(spec.urdf, {s.map.floating_base});
  s.map.bind(s.model);
  return s;
}

}  // namespace stickbot::infer

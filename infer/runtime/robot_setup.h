// infer/runtime/robot_setup.h — a robot and its bound retargeting map from the command line's
// --robot / --map / --auto-map, the way `stickbot retarget` resolves them
// (infer/robot/robot_library.h, models/retarget/<robot>.map.json).
#pragma once

#include <string>

#include "infer/retarget/retarget_map.h"
#include "infer/robot/robot_model.h"

namespace stickbot::infer {

struct RobotSetup {
  RobotModel model;
  RetargetMap map;  // bound to model
  std::string map_source;
};

// Throws std::invalid_argument for unknown robots, missing maps, maps that do not bind.
RobotSetup load_robot_setup(const std::string& robot, const std::string& map_path, bool auto_map);

}  // namespace stickbot::infer

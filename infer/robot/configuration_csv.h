// infer/robot/configuration_csv.h — joint configurations from a CSV whose header names joints
// (the input of `stickbot robot fk`, the same convention as ../shared/bench/kdl_peer.cpp fk).
//
// Header: any of the model's joint names (missing joints = 0), optional root columns
// x,y,z,qx,qy,qz,qw (root position m, orientation quaternion scalar-last; identity when absent),
// optional "time" (ignored). Unknown column names are listed in `ignored`. A mimic joint's
// column is ignored (it follows its master). Values in radians / metres.
// Errors: std::invalid_argument "FILE:LINE: expected N numbers, got M" / "not a number".
#pragma once

#include <string>
#include <vector>

#include "infer/robot/robot_model.h"

namespace stickbot::infer {

struct ConfigurationRow {
  Pose base;
  Eigen::VectorXd q;
};

std::vector<ConfigurationRow> read_configuration_csv(const std::string& path, const RobotModel& model,
                                                     std::vector<std::string>* ignored = nullptr);

}  // namespace stickbot::infer

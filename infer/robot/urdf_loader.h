// infer/robot/urdf_loader.h — builds a RobotModel from a URDF file or string with urdfdom.
//
// Supported joints: revolute, continuous, prismatic, fixed, and <mimic> on any movable joint
// (NAO's RHipYawPitch, finger couplings). floating/planar joints inside the tree are rejected.
// The configuration order is the URDF document order of the independent movable joints
// (urdfdom keeps joints in a name-sorted map, so the order is read from the XML with TinyXML,
// the XML library urdfdom itself uses; all kinematic parsing is urdfdom's).
//
// Errors: std::invalid_argument with the file name and what was wrong (malformed XML with its
// line, urdfdom rejection, no movable joints, mimic of an unknown joint, unsupported joint).
#pragma once

#include <string>

#include "infer/robot/robot_model.h"

namespace stickbot::infer {

struct LoadOptions {
  bool floating_base = false;  // legged robots: true (root position + orientation are unknowns)
};

RobotModel load_urdf_file(const std::string& path, const LoadOptions& options = {});
// `source` names the text in error messages.
RobotModel load_urdf_string(const std::string& xml, const std::string& source, const LoadOptions& options = {});

}  // namespace stickbot::infer

// infer/render/trajectory_reader.h — reads back the robot trajectory files `stickbot retarget`
// writes (infer/retarget/trajectory_io.h, docs/formats-trajectory.md), for rendering them.
//
// Contract
//   read_trajectory(path, model, unitree_fps): the format comes from the file: .json, .h5, and
//   .csv — with a "time,x,y,z,qx,qy,qz,qw,<joints>" header it is `csv`, a first row of numbers
//   is `unitree-csv`. The result is in model q order (csv/json/h5 name their joints; those
//   names must be exactly the model's independent joints, in any order; unitree-csv rows must
//   hold 7 + model.nq() numbers, joints in URDF document order). Root quaternions are
//   scalar-last and normalised on reading. fps: json/h5 store it, csv derives it from the time
//   column (2+ rows), unitree-csv (which has no time) takes `unitree_fps` (its convention: 30).
//   Errors: std::invalid_argument "FILE:LINE: ..." / "FILE: joint 'x' is not a joint of ROBOT"
//   / "FILE: no frames"; non-finite numbers are rejected with their row.
#pragma once

#include <string>

#include "infer/retarget/trajectory.h"
#include "infer/robot/robot_model.h"

namespace stickbot::infer::render {

Trajectory read_trajectory(const std::string& path, const RobotModel& model, double unitree_fps = 30);

// True when `path` is an HDF5 file holding a trajectory (a joint_pos dataset at its root).
bool is_trajectory_h5(const std::string& path);

}  // namespace stickbot::infer::render

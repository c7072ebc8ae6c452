// infer/retarget/trajectory_io.h — robot trajectory files (docs/formats-trajectory.md).
//
//   unitree-csv  no header; per frame x,y,z,qx,qy,qz,qw,q_0..q_{N-1}: root link position (m,
//                world, z up), orientation quaternion scalar-last, joints in URDF document
//                order — the layout of Unitree's LAFAN1 retargeting release, read by
//                BeyondMimic / mjlab csv_to_npz (they expect 30 fps).
//   csv          header "time,x,y,z,qx,qy,qz,qw,<joint names>", then one row per frame; readable
//                by `stickbot robot fk --q`.
//   json         {"fps", "joint_names", "root_pos": [[x,y,z]...], "root_quat_xyzw": [...],
//                 "joint_pos": [[...]...]}
//   h5           datasets joint_pos (frames x N), root_pos (frames x 3), root_quat_xyzw
//                (frames x 4), joint_names (strings); attribute fps.
// Written atomically (temp file + rename): a failed write leaves no file. Numbers with 9
// significant digits.
#pragma once

#include <string>

#include "infer/retarget/trajectory.h"

namespace stickbot::infer {

enum class TrajectoryFormat { UnitreeCsv, Csv, Json, H5 };
TrajectoryFormat parse_trajectory_format(const std::string& s);  // throws std::invalid_argument

void write_trajectory(const std::string& path, const Trajectory& trajectory, TrajectoryFormat format);
std::string trajectory_text(const Trajectory& trajectory, TrajectoryFormat format);  // text formats only

}  // namespace stickbot::infer

// infer/runtime/command_writer.h — joint commands as text (docs/formats-stream.md), formatted
// into a buffer sized at construction (no allocation per command). Numbers are the shortest
// text that reads back to the same double (std::to_chars): the stream is exact.
//
//   json     header  {"stickbot": "infer", "robot", "fps", "joint_names": [...],
//                      "base_fields": ["x","y","z","qx","qy","qz","qw"]}
//            frames  {"t", "i", "status", "held", "frozen", "base": [x,y,z,qx,qy,qz,qw], "q": [...]}
//   csv      header  time,x,y,z,qx,qy,qz,qw,<joint names>   (the trajectory csv of
//            frames  one row per command                    docs/formats-trajectory.md)
//   unitree  no header; x,y,z,qx,qy,qz,qw,<joints> per row (the unitree-csv recording layout)
// Joints in URDF document order (RobotModel q order), radians / metres; base position metres,
// orientation quaternion scalar-last with w >= 0.
#pragma once

#include <string>
#include <vector>

#include "infer/runtime/command.h"

namespace stickbot::infer {

enum class CommandFormat { Json, Csv, UnitreeCsv };
CommandFormat parse_command_format(const std::string& s);  // json | csv | unitree-csv

class CommandWriter {
 public:
  CommandWriter(CommandFormat format, const std::string& robot, double fps, const std::vector<std::string>& joint_names);
  // The header line ("" for unitree-csv), with its newline.
  std::string header() const;
  // One command, with its newline; valid until the next call.
  const char* format(const Command& c, size_t& length);

 private:
  CommandFormat format_;
  std::string robot_;
  double fps_;
  std::vector<std::string> names_;
  std::vector<char> buf_;
};

}  // namespace stickbot::infer

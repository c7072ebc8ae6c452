// data/c3d.h — C3D motion-capture files: header, parameters, 3D points, analog channels.
//
// Contract
//   read_c3d(path) reads the three processor types (Intel, DEC, SGI/MIPS; parameter block
//   byte 4), scaled-integer (POINT:SCALE > 0) and float (POINT:SCALE < 0) data.
//   Facts are kept as the file states them: header fields, every parameter (numbers and
//   strings), point rate, analog rate. Points are converted to metres using POINT:UNITS
//   (default mm); a point whose residual word is negative is invalid and becomes NaN.
//   residual[t * P + p] is in metres (-1 when invalid); camera_mask holds the 7 camera bits.
//   analog[(t * S + s) * A + a] = (raw - ANALOG:OFFSET[a]) * ANALOG:SCALE[a] * ANALOG:GEN_SCALE for
//   frame t, sub-sample s (S = analog samples per point frame), channel a, in ANALOG:UNITS.
//   Every structural problem fails with "FILE: byte N: expected X, got Y".
//   Truncated data: by default a file that ends before the declared frames fails; with
//   allow_truncated the complete frames present are read (frames_in_file) and `warning` says so.
//   write_c3d writes a C3dFile (its parameters, points and analog data) with a chosen processor
//   type and storage (float or scaled integer); used to convert and to test the reader.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "data/binary.h"
#include "data/markers.h"

namespace stickbot::data {

struct C3dParameter {
  std::string group, name, description;
  int type = 0;               // -1 char, 1 byte, 2 int16, 4 float
  std::vector<int> dims;
  std::vector<double> numbers;      // numeric data, in file order
  std::vector<std::string> strings; // char data: dims[0] characters per string, trailing spaces trimmed
};

struct C3dFile {
  std::string source;
  Processor processor = Processor::Intel;
  // header (block 1)
  int header_points = 0, header_analog_per_frame = 0, first_frame = 0, last_frame = 0;
  int max_gap = 0, data_start = 0, header_analog_samples = 0;
  double header_scale = 0, header_rate = 0;
  // resolved
  int points = 0, frames = 0, frames_in_file = 0, analog_channels = 0, analog_samples = 0;  // samples per point frame
  double point_rate = 0, analog_rate = 0, point_scale = 0;
  bool float_data = false;
  std::string point_units = "mm";
  double metres_per_unit = 0.001;
  std::vector<std::string> labels, descriptions, analog_labels, analog_units;
  std::vector<C3dParameter> parameters;
  std::string warning;
  std::vector<Eigen::Vector3d> point_data;  // frames_in_file * points, metres, NaN when invalid
  std::vector<float> residual;              // frames * points
  std::vector<uint8_t> camera_mask;         // frames * points
  std::vector<double> analog;               // frames_in_file * analog_samples * analog_channels

  const C3dParameter* param(const std::string& group, const std::string& name) const;
};

C3dFile read_c3d(const std::string& path, bool allow_truncated = false);
C3dFile parse_c3d(const std::string& source, const std::string& bytes, bool allow_truncated = false);
void write_c3d(const std::string& path, const C3dFile& c3d, Processor processor, bool float_data);
std::string format_c3d(const C3dFile& c3d, Processor processor, bool float_data);

MarkerTable c3d_markers(const C3dFile& c3d);

}  // namespace stickbot::data

// data/markers.h — labelled 3D point trajectories (C3D points, TRC, Motive CSV).
//
// Contract
//   positions[(t * M + m)] is marker m at frame t in metres, NaN for every coordinate when the
//   marker is missing (occluded, invalid residual, empty cell). rate in Hz. Labels are unique.
//   up_axis: the vertical axis of the source ("y" for TRC/Motive, "z" for most C3D labs).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace stickbot::data {

struct MarkerTable {
  std::string source;
  std::vector<std::string> labels;
  int frames = 0;
  double rate = 0;
  std::vector<Eigen::Vector3d> positions;  // frames * labels.size()
  std::string up_axis = "y";
  std::string source_units;                // as the file declared them ("mm", "m", ...)

  int markers() const { return int(labels.size()); }
  const Eigen::Vector3d& at(int t, int m) const { return positions[size_t(t) * labels.size() + m]; }
  Eigen::Vector3d& at(int t, int m) { return positions[size_t(t) * labels.size() + m]; }
  int find(const std::string& label) const;
  // Fraction of marker samples that are missing.
  double missing_fraction() const;
};

}  // namespace stickbot::data

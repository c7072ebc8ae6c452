// data/asf.h — Acclaim skeleton file (ASF) reader, and its conversion to a Skeleton.
//
// Contract
//   read_asf(path) parses :units (mass, length, angle deg|rad), :root (order, axis, position,
//   orientation), :bonedata (id, name, direction, length, axis + order, dof, limits) and
//   :hierarchy. Values are kept as the file states them (lengths in file units, angles in
//   radians after :units angle). Errors: DataError "FILE:LINE: expected ...".
//   metres_per_unit: Acclaim lengths are inches scaled by `length` (CMU/HDM05: 0.45), so
//   metres = value / length * 0.0254 unless the caller overrides it.
//   acclaim_skeleton(asf) builds the Skeleton used everywhere else: joint "root", one joint per
//   bone at the bone's start (its parent's end), and "<bone>_end" joints at the ends of leaf bones.
//   Offsets are world-axis vectors at rest (direction * length), in metres.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "data/skeleton.h"

namespace stickbot::data {

// dof kinds as AMC columns: rx ry rz tx ty tz l
enum class AcclaimDof { RX, RY, RZ, TX, TY, TZ, L };

struct AcclaimBone {
  int id = 0;
  std::string name;
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // unit, world axes at rest
  double length = 0;                                    // file units
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();       // radians
  std::array<int, 3> axis_order{0, 1, 2};               // "XYZ" -> applied x, then y, then z
  std::vector<AcclaimDof> dofs;
  std::vector<std::pair<double, double>> limits;        // per dof, radians or file units
  int parent = -1;                                      // bone index, -1 = root
  long line = 0;
};

struct AcclaimSkeleton {
  std::string source;
  double mass_unit = 1, length_unit = 1;
  bool degrees = true;
  std::vector<AcclaimDof> root_order;                   // AMC column order of the root
  std::array<int, 3> root_axis_order{0, 1, 2};
  Eigen::Vector3d root_position = Eigen::Vector3d::Zero();
  Eigen::Vector3d root_orientation = Eigen::Vector3d::Zero();  // radians
  std::vector<AcclaimBone> bones;                       // in hierarchy (topological) order
  double metres_per_unit = 0.0254;

  int find(const std::string& name) const;
};

// metres_per_unit <= 0: from :units length (0.0254 / length).
AcclaimSkeleton read_asf(const std::string& path, double metres_per_unit = 0);
AcclaimSkeleton parse_asf(const std::string& source, const std::string& text, double metres_per_unit = 0);

Skeleton acclaim_skeleton(const AcclaimSkeleton& asf);
// Local rest frame of a bone relative to the world: C = R(axis) in the bone's axis order.
Eigen::Matrix3d acclaim_axis_matrix(const AcclaimBone& b);

}  // namespace stickbot::data

// data/rotation.h — rotation conventions used everywhere in data/ (radians, column vectors).
//
// Contract
//   * Axes are 0 = x, 1 = y, 2 = z. Rotations act on column vectors: v_parent = R v_child.
//   * compose_euler(axes, angles, n, outer_first):
//       outer_first = true  -> R = R_axes[0] * R_axes[1] * ... (BVH: channels as listed)
//       outer_first = false -> R = R_axes[n-1] * ... * R_axes[0] (Acclaim: first listed applied first)
//   * euler_from_matrix inverts the outer-first form for 3 distinct axes and returns the solution
//     closest to `near` (each angle within pi of it), so exported Euler curves stay continuous.
//   * twist_angle(q, axis): swing-twist decomposition q = swing * twist with twist about the unit
//     `axis` (expressed in q's local frame, applied first); returns the twist angle in (-pi, pi].
//   * rot6d: the continuous 6D representation of Zhou et al. 2019 — the first two columns of R,
//     stored (r00, r10, r20, r01, r11, r21).
#pragma once

#include <Eigen/Geometry>

namespace stickbot::data {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Wraps an angle to (-pi, pi].
double wrap_angle(double a);

Eigen::Matrix3d axis_rotation(int axis, double angle);
Eigen::Quaterniond axis_quaternion(int axis, double angle);
Eigen::Quaterniond compose_euler(const int* axes, const double* angles, int n, bool outer_first);
Eigen::Vector3d euler_from_matrix(const Eigen::Matrix3d& R, const int axes[3], const Eigen::Vector3d& near);

double twist_angle(const Eigen::Quaterniond& q, const Eigen::Vector3d& axis);

void rot6d(const Eigen::Matrix3d& R, double out[6]);

}  // namespace stickbot::data

#include "data/rotation.h"

#include <algorithm>
#include <cmath>

namespace stickbot::data {

double wrap_angle(double a) {
  if (!std::isfinite(a)) return a;
  a = std::remainder(a, 2 * kPi);  // [-pi, pi]
  if (a <= -kPi) a += 2 * kPi;
  return a;
}

Eigen::Matrix3d axis_rotation(int axis, double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

Eigen::Quaterniond axis_quaternion(int axis, double angle) {
  const double h = 0.5 * angle, s = std::sin(h);
  Eigen::Quaterniond q(std::cos(h), 0, 0, 0);
  q.vec()[axis] = s;
  return q;
}

Eigen::Quaterniond compose_euler(const int* axes, const double* angles, int n, bool outer_first) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (int i = 0; i < n; ++i) {
    const Eigen::Quaterniond r = axis_quaternion(axes[i], angles[i]);
    q = outer_first ? q * r : r * q;
  }
  return q;
}

// R = Ra(x) Rb(y) Rc(z) with (a, b, c) a permutation of (0, 1, 2).
Eigen::Vector3d euler_from_matrix(const Eigen::Matrix3d& R, const int axes[3], const Eigen::Vector3d& near) {
  const int a = axes[0], b = axes[1], c = axes[2];
  // sign of the permutation: +1 for cyclic (xyz, yzx, zxy), -1 otherwise
  const double s = ((b - a + 3) % 3 == 1) ? 1.0 : -1.0;
  // For R = Ra Rb Rc: R(a,c) = s*sin(y); R(a,a) = cos y cos z..., standard Tait-Bryan extraction.
  const double sy = std::clamp(s * R(a, c), -1.0, 1.0);
  double x, y, z;
  y = std::atan2(s * R(a, c), std::hypot(R(a, a), R(a, b)));  // better conditioned than asin near +-pi/2
  if (std::abs(sy) < 1 - 1e-12) {
    x = std::atan2(-s * R(b, c), R(c, c));
    z = std::atan2(-s * R(a, b), R(a, a));
  } else {  // gimbal lock: only a combination of x and z is defined; keep x at its previous value
    x = near[0];
    const Eigen::Matrix3d M = axis_rotation(b, y).transpose() * axis_rotation(a, x).transpose() * R;
    const int u = (c + 1) % 3, v = (c + 2) % 3;
    z = std::atan2(M(v, u), M(u, u));
  }
  Eigen::Vector3d e1(x, y, z), e2(x + kPi, kPi - y, z + kPi);
  auto unwrap = [&](Eigen::Vector3d e) {
    for (int i = 0; i < 3; ++i) e[i] = near[i] + wrap_angle(e[i] - near[i]);
    return e;
  };
  e1 = unwrap(e1);
  e2 = unwrap(e2);
  return (e1 - near).squaredNorm() <= (e2 - near).squaredNorm() ? e1 : e2;
}

double twist_angle(const Eigen::Quaterniond& q, const Eigen::Vector3d& axis) {
  const double p = q.vec().dot(axis);
  if (p * p + q.w() * q.w() < 1e-20) return 0;  // a swing of (nearly) pi: the twist is undefined
  return wrap_angle(2 * std::atan2(p, q.w()));
}

void rot6d(const Eigen::Matrix3d& R, double out[6]) {
  for (int i = 0; i < 3; ++i) {
    out[i] = R(i, 0);
    out[3 + i] = R(i, 1);
  }
}

}  // namespace stickbot::data

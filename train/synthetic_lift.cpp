#include "train/synthetic_lift.h"

#include <Eigen/Geometry>
#include <cmath>

#include "nn/rng.h"

namespace stickbot::train {

namespace {

constexpr int kJoints = 17;
// Parent of each h36m17 joint (-1 = root) and its rest offset from the parent, metres, for a
// 1.75 m person; x to the person's left, y forward, z up.
constexpr int kParent[kJoints] = {-1, 0, 1, 2, 0, 4, 5, 0, 7, 8, 9, 8, 11, 12, 8, 14, 15};
const double kOffset[kJoints][3] = {
    {0, 0, 0},         {-0.12, 0, 0},  {0, 0, -0.44}, {0, 0, -0.43}, {0.12, 0, 0},   {0, 0, -0.44},
    {0, 0, -0.43},     {0, 0, 0.23},   {0, 0, 0.25},  {0, 0, 0.10},  {0, 0.02, 0.13}, {0.17, 0, 0},
    {0, 0, -0.28},     {0, 0, -0.25},  {-0.17, 0, 0}, {0, 0, -0.28}, {0, 0, -0.25}};

// Joint-angle ranges (radians) about x (flexion), y (abduction), z (twist) for the joint whose
// rotation moves the segment to the given child; 0 for joints that carry no rotation here.
struct Range { double lo[3], hi[3]; };
Range range_of(int j) {
  const double d = M_PI / 180;
  switch (j) {
    case 1: case 4:  // hips: +x rotation swings the thigh forward
      return {{-30 * d, -30 * d, -30 * d}, {100 * d, 30 * d, 30 * d}};
    case 2: case 5:  // knees: a hinge that swings the shank backward
      return {{-130 * d, 0, 0}, {0, 0, 0}};
    case 7: case 8:  // spine
      return {{-25 * d, -20 * d, -30 * d}, {40 * d, 20 * d, 30 * d}};
    case 9:  // neck
      return {{-30 * d, -25 * d, -50 * d}, {40 * d, 25 * d, 50 * d}};
    case 11: case 14:  // shoulders: the arm hangs down at rest, +x raises it forward
      return {{-60 * d, -90 * d, -60 * d}, {170 * d, 90 * d, 60 * d}};
    case 12: case 15:  // elbows
      return {{0, 0, 0}, {140 * d, 0, 0}};
    default:
      return {{0, 0, 0}, {0, 0, 0}};
  }
}

}  // namespace

LiftSamples synthetic_lift(nn::Index n, uint64_t seed) {
  using Eigen::AngleAxisd;
  using Eigen::Matrix3d;
  using Eigen::Vector3d;
  nn::Rng rng(seed);
  LiftSamples s{nn::Mat<float>(2 * kJoints, n), nn::Mat<float>(3 * kJoints, n)};
  // R[j] is joint j's global rotation; it moves j's children, so range_of(j) bounds it.
  for (nn::Index i = 0; i < n; ++i) {
    const double scale = rng.uniform(1.5, 1.95) / 1.75;
    Matrix3d R[kJoints];
    Vector3d p[kJoints];
    R[0] = AngleAxisd(rng.uniform(0, 2 * M_PI), Vector3d::UnitZ()).toRotationMatrix();
    p[0] = Vector3d::Zero();
    for (int j = 0; j < kJoints; ++j) {
      if (j > 0) {
        const int par = kParent[j];
        p[j] = p[par] + R[par] * (scale * Vector3d(kOffset[j][0], kOffset[j][1], kOffset[j][2]));
        R[j] = R[par];
      }
      const Range r = range_of(j);
      R[j] = R[j] * AngleAxisd(rng.uniform(r.lo[2], r.hi[2]), Vector3d::UnitZ()) *
             AngleAxisd(rng.uniform(r.lo[1], r.hi[1]), Vector3d::UnitY()) *
             AngleAxisd(rng.uniform(r.lo[0], r.hi[0]), Vector3d::UnitX());
    }
    // Camera looking at the pelvis (at 1 m height) from a random direction.
    const double az = rng.uniform(0, 2 * M_PI), dist = rng.uniform(3, 6), h = rng.uniform(0.8, 1.8);
    const Vector3d pelvis(0, 0, 0.95 * scale), eye = pelvis + Vector3d(dist * std::cos(az), dist * std::sin(az), h - 0.95 * scale);
    const Vector3d fwd = (pelvis - eye).normalized(), right = fwd.cross(Vector3d::UnitZ()).normalized(), down = fwd.cross(right);
    Matrix3d Rc;  // world -> camera (x right, y down, z forward)
    Rc.row(0) = right; Rc.row(1) = down; Rc.row(2) = fwd;
    const Vector3d root_cam = Rc * (pelvis - eye);
    const double f = 1000;
    const double u0 = f * root_cam.x() / root_cam.z(), v0 = f * root_cam.y() / root_cam.z();
    for (int j = 0; j < kJoints; ++j) {
      const Vector3d pc = Rc * (pelvis + p[j] - eye);
      s.x(2 * j, i) = float(f * pc.x() / pc.z() - u0);
      s.x(2 * j + 1, i) = float(f * pc.y() / pc.z() - v0);
      const Vector3d rel = pc - root_cam;
      for (int c = 0; c < 3; ++c) s.y(3 * j + c, i) = float(rel(c));
    }
  }
  return s;
}

ZScore ZScore::fit(const nn::Mat<float>& m) {
  ZScore z;
  z.mean = m.rowwise().mean();
  z.std = ((m.colwise() - z.mean).array().square().rowwise().sum() / float(std::max<nn::Index>(m.cols(), 1)))
              .sqrt()
              .max(1e-6f)
              .matrix();
  return z;
}

void ZScore::apply(nn::Mat<float>& m) const {
  m = ((m.colwise() - mean).array().colwise() / std.array()).matrix();
}

void ZScore::invert(nn::Mat<float>& m) const {
  m = ((m.array().colwise() * std.array()).matrix().colwise() + mean);
}

}  // namespace stickbot::train

#include "data/labels.h"

#include <algorithm>
#include <cmath>

#include "data/error.h"
#include "data/rotation.h"

namespace stickbot::data {

LabelSetup setup_labels(const Skeleton& skel, const SkeletonMap& map) {
  if (!map.has_limbs) fail(map.source_file + ": the map has no \"limbs\", so twist labels cannot be computed");
  LabelSetup s;
  const Poses rest = rest_pose(skel);
  for (int l = 0; l < kLimbs; ++l) {
    const LimbRule& r = map.limbs[l];
    const std::string where = map.source_file + " (limbs." + kLimbNames[l] + ")";
    LimbJoints& j = s.limbs[l];
    j.segment = skel.require(r.segment, where);
    j.parent = skel.require(r.parent, where);
    j.from = skel.require(r.from, where);
    j.to = skel.require(r.to, where);
    const Eigen::Vector3d d = rest.pos(0, j.to) - rest.pos(0, j.from);
    if (d.norm() < 1e-9) fail(where + ": 'from' and 'to' coincide at rest; the long axis is undefined");
    s.par_rest[l] = rest.rot(0, j.parent);
    s.axis_local[l] = rest.rot(0, j.segment).transpose() * d.normalized();
    // the label's reference: the rest pose, turned by the map's optional reference rotation
    const Eigen::Quaterniond ref(Eigen::AngleAxisd(r.reference_angle, r.reference_axis));
    s.rest_rel[l] = (Eigen::Quaterniond(s.par_rest[l].transpose() * rest.rot(0, j.segment)) * ref).normalized();
    s.seg_rest[l] = s.par_rest[l] * s.rest_rel[l].toRotationMatrix();
  }
  if (!map.lateral_from.empty()) {
    const int a = skel.require(map.lateral_from, map.source_file + " (lateral)");
    const int b = skel.require(map.lateral_to, map.source_file + " (lateral)");
    const Eigen::Vector3d d = rest.pos(0, b) - rest.pos(0, a);
    if (d.norm() < 1e-9) fail(map.source_file + ": lateral 'from' and 'to' coincide at rest");
    s.lateral_rest = d.normalized();
  }
  return s;
}

void compute_labels(const LabelSetup& s, const Poses& p, TwistMethod method, Labels& out) {
  const int T = p.frames;
  out.frames = T;
  out.twist.resize(size_t(T) * kLimbs);
  out.flexion.resize(size_t(T) * 4);
  out.arm_total.resize(size_t(T) * 2);
  out.rotation.resize(size_t(T) * kLimbs * 9);
  out.rot6d.resize(size_t(T) * kLimbs * 6);
  out.mask.assign(size_t(T) * kLimbs, 0);
  const double singular_cos = std::cos(10 * kDeg);
#pragma omp parallel for schedule(static)
  for (int t = 0; t < T; ++t) {
    Eigen::Vector3d dir[kLimbs];
    for (int l = 0; l < kLimbs; ++l) {
      const LimbJoints& j = s.limbs[l];
      const Eigen::Matrix3d& Gs = p.rot(t, j.segment);
      const Eigen::Matrix3d& Gp = p.rot(t, j.parent);
      dir[l] = p.pos(t, j.to) - p.pos(t, j.from);
      const double n = dir[l].norm();
      dir[l] = n > 0 ? Eigen::Vector3d(dir[l] / n) : Eigen::Vector3d::Zero();
      double tw;
      if (method == TwistMethod::SwingTwist) {
        const Eigen::Quaterniond D = s.rest_rel[l].conjugate() * Eigen::Quaterniond(Gp.transpose() * Gs);
        tw = twist_angle(D.normalized(), s.axis_local[l]);
      } else {
        const Eigen::Vector3d& u = dir[l];
        const Eigen::Vector3d m = Gp * (s.par_rest[l].transpose() * s.lateral_rest);
        const Eigen::Vector3d a = Gs * (s.seg_rest[l].transpose() * s.lateral_rest);
        const Eigen::Vector3d r = m - m.dot(u) * u, q = a - a.dot(u) * u;
        if (r.norm() < 1e-6 || q.norm() < 1e-6) tw = NAN;
        else tw = std::atan2(u.dot(r.cross(q)), r.dot(q));
        if (std::abs(m.dot(u)) > singular_cos) out.mask[size_t(t) * kLimbs + l] |= kMaskSingular;
      }
      out.twist[size_t(t) * kLimbs + l] = tw;
      const Eigen::Matrix3d R = Gs * s.seg_rest[l].transpose();
      double* rm = out.rotation.data() + (size_t(t) * kLimbs + l) * 9;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) rm[a * 3 + b] = R(a, b);
      rot6d(R, out.rot6d.data() + (size_t(t) * kLimbs + l) * 6);
    }
    // flexion: elbow_l (upperarm_l, forearm_l), elbow_r, knee_l (thigh_l, shank_l), knee_r
    const int prox[4] = {0, 1, 4, 5}, dist[4] = {2, 3, 6, 7};
    for (int i = 0; i < 4; ++i) {
      const double c = std::clamp(dir[prox[i]].dot(dir[dist[i]]), -1.0, 1.0);
      out.flexion[size_t(t) * 4 + i] = std::atan2(dir[prox[i]].cross(dir[dist[i]]).norm(), c);
    }
    for (int side = 0; side < 2; ++side)
      out.arm_total[size_t(t) * 2 + side] = wrap_angle(out.twist[size_t(t) * kLimbs + side] + out.twist[size_t(t) * kLimbs + 2 + side]);
  }
}

}  // namespace stickbot::data

#include "data/fk.h"

#include "data/error.h"

namespace stickbot::data {

void forward_kinematics(const Skeleton& skel, const Motion& m, Poses& out) {
  const int J = skel.size();
  if (m.joints != J) fail("motion has " + std::to_string(m.joints) + " joints, skeleton " + std::to_string(J));
  const bool has_tr = !m.joint_translation.empty();
  out.frames = m.frames;
  out.joints = J;
  out.position.resize(size_t(m.frames) * J);
  out.rotation.resize(size_t(m.frames) * J);
  std::vector<int> parent(J);
  for (int j = 0; j < J; ++j) parent[j] = skel.joints[j].parent;
#pragma omp parallel for schedule(static)
  for (int t = 0; t < m.frames; ++t) {
    const size_t base = size_t(t) * J;
    Eigen::Vector3d* P = out.position.data() + base;
    Eigen::Matrix3d* G = out.rotation.data() + base;
    const Eigen::Quaterniond* R = m.rotation.data() + base;
    G[0] = R[0].toRotationMatrix();
    P[0] = m.root_translation[t];
    for (int j = 1; j < J; ++j) {
      const int p = parent[j];
      const Eigen::Vector3d& off = has_tr ? m.joint_translation[base + j] : skel.joints[j].offset;
      P[j] = P[p] + G[p] * off;
      G[j] = G[p] * R[j].toRotationMatrix();
    }
  }
}

Poses forward_kinematics(const Skeleton& skel, const Motion& motion) {
  Poses p;
  forward_kinematics(skel, motion, p);
  return p;
}

Poses rest_pose(const Skeleton& skel) {
  Motion m;
  m.fps = 1;
  m.resize(1, skel.size());
  return forward_kinematics(skel, m);
}

}  // namespace stickbot::data

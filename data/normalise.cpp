#include "data/normalise.h"

#include <algorithm>
#include <cmath>

#include "data/error.h"

namespace stickbot::data {

int axis_index(const std::string& a) {
  if (a == "x" || a == "X") return 0;
  if (a == "y" || a == "Y") return 1;
  if (a == "z" || a == "Z") return 2;
  fail("expected an up axis x, y or z, got '" + a + "'");
}

Eigen::Vector3d pelvis_centre(const Eigen::Vector3d* f, const KeypointSet& set) {
  if (set.origin >= 0) return f[set.origin];
  if (set.left_hip < 0 || set.right_hip < 0) fail("keypoint set " + set.name + " has no \"frame\" (origin / left / right)");
  return 0.5 * (f[set.left_hip] + f[set.right_hip]);
}

NormaliseResult normalise_stones(const std::vector<Eigen::Vector3d>& in, int T, const KeypointSet& set, int up, bool scale,
                                 std::vector<Eigen::Vector3d>& out) {
  const int K = set.size();
  if (set.left_hip < 0 || set.right_hip < 0) fail("keypoint set " + set.name + " has no \"frame\" for normalisation");
  out.resize(size_t(T) * K);
  // world axes -> (lateral plane axes a, b, vertical up) so the rotation is about `up`
  const int a = (up + 1) % 3, b = (up + 2) % 3;
  for (int t = 0; t < T; ++t) {
    const Eigen::Vector3d* f = in.data() + size_t(t) * K;
    const Eigen::Vector3d o = pelvis_centre(f, set);
    const Eigen::Vector3d lat = f[set.left_hip] - f[set.right_hip];
    const double la = lat[a], lb = lat[b];
    const double n = std::hypot(la, lb);
    Eigen::Vector3d* g = out.data() + size_t(t) * K;
    if (!o.allFinite() || !(n > 1e-9)) {
      for (int k = 0; k < K; ++k) g[k].setConstant(NAN);
      continue;
    }
    // unit vectors in world: X' = horizontal lateral, Y' = up, Z' = X' x Y'
    Eigen::Vector3d X = Eigen::Vector3d::Zero(), Y = Eigen::Vector3d::Zero();
    X[a] = la / n;
    X[b] = lb / n;
    Y[up] = 1;
    const Eigen::Vector3d Z = X.cross(Y);
    for (int k = 0; k < K; ++k) {
      const Eigen::Vector3d d = f[k] - o;
      g[k] = Eigen::Vector3d(d.dot(X), d.dot(Y), d.dot(Z));
    }
  }
  NormaliseResult r;
  if (scale) {
    std::vector<double> rms;
    for (int t = 0; t < T; ++t) {
      double s = 0;
      int n = 0;
      for (int k = 0; k < K; ++k) {
        const Eigen::Vector3d& v = out[size_t(t) * K + k];
        if (v.allFinite()) {
          s += v.squaredNorm();
          ++n;
        }
      }
      if (n) rms.push_back(std::sqrt(s / n));
    }
    if (!rms.empty()) {
      std::nth_element(rms.begin(), rms.begin() + rms.size() / 2, rms.end());
      r.scale = rms[rms.size() / 2];
      if (r.scale > 0)
        for (auto& v : out) v /= r.scale;
    }
  }
  return r;
}

}  // namespace stickbot::data

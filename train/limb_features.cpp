#include "train/limb_features.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace stickbot::train {

namespace {

using Eigen::Vector3d;

// Below this sine of the angle between two directions a plane through them is taken as
// undefined; features built on it fade to 0 linearly from here (20 deg = the label mask's
// straight-elbow threshold, so every frame with an arm label sees them at full strength).
const double kPlaneSine = std::sin(20.0 * 3.14159265358979323846 / 180.0);

double strength(double sine) { return std::isfinite(sine) ? std::clamp(sine / kPlaneSine, 0.0, 1.0) : 0.0; }

Vector3d unit(const Vector3d& v) {
  const double n = v.norm();
  return n > 1e-12 && std::isfinite(n) ? Vector3d(v / n) : Vector3d::Zero();
}

Vector3d perp(const Vector3d& v, const Vector3d& u) { return v - v.dot(u) * u; }

// The shortest rotation taking unit a to unit b, applied to v (v unchanged when a ~ b or a ~ -b).
Vector3d swing(const Vector3d& a, const Vector3d& b, const Vector3d& v) {
  const Vector3d axis = a.cross(b);
  const double s = axis.norm();
  if (s < 1e-12) return v;
  return Eigen::AngleAxisd(std::atan2(s, a.dot(b)), axis / s) * v;
}

// A frame from a main axis x and a second direction roughly along y (rows = axes).
Eigen::Matrix3d frame(const Vector3d& x_dir, const Vector3d& y_dir) {
  const Vector3d x = unit(x_dir), y = unit(perp(y_dir, x));
  Eigen::Matrix3d R;
  R.row(0) = x.transpose();
  R.row(1) = y.transpose();
  R.row(2) = x.cross(y).transpose();
  return R;
}

// (cos, sin) of the angle about unit axis u from reference r to direction d (both perpendicular
// to u), times w; (0, 0) when either is undefined.
void angle_about(const Vector3d& u, const Vector3d& r, const Vector3d& d, double w, float*& out) {
  const Vector3d a = unit(r), b = unit(d);
  const bool ok = a.squaredNorm() > 0 && b.squaredNorm() > 0;
  *out++ = ok ? float(w * a.dot(b)) : 0.f;
  *out++ = ok ? float(w * a.cross(b).dot(u)) : 0.f;
}

void put(const Vector3d& v, float*& out) {
  for (int i = 0; i < 3; ++i) *out++ = std::isfinite(v[i]) ? float(v[i]) : 0.f;
}

}  // namespace

LimbFeatureIndex LimbFeatureIndex::from(const data::KeypointSet& set) {
  LimbFeatureIndex ix;
  auto need = [&](const std::string& name) {
    const int k = set.find(name);
    if (k < 0)
      throw std::invalid_argument("inputs.limb_frames needs the keypoint " + name + ", which the keypoint set '" +
                                  set.name + "' does not have (use stick24 or a set with Kinect v2 names)");
    return k;
  };
  ix.spine_base = need("SpineBase");
  ix.spine_mid = need("SpineMid");
  ix.spine_shoulder = need("SpineShoulder");
  const char* side[2] = {"Left", "Right"};
  for (int s = 0; s < 2; ++s) {
    const std::string S = side[s];
    ix.shoulder[s] = need("Shoulder" + S);
    ix.elbow[s] = need("Elbow" + S);
    ix.wrist[s] = need("Wrist" + S);
    ix.hand_tip[s] = need("HandTip" + S);
    ix.thumb[s] = need("Thumb" + S);
    ix.hip[s] = need("Hip" + S);
    ix.knee[s] = need("Knee" + S);
    ix.ankle[s] = need("Ankle" + S);
    ix.foot[s] = need("Foot" + S);
  }
  return ix;
}

void limb_features(const LimbFeatureIndex& ix, const float* pos, float* out) {
  auto P = [&](int k) { return Vector3d(pos[3 * k], pos[3 * k + 1], pos[3 * k + 2]); };
  const Eigen::Matrix3d thorax = frame(P(ix.shoulder[0]) - P(ix.shoulder[1]), P(ix.spine_shoulder) - P(ix.spine_mid));
  // The pelvis from the rigid triangle of hips and pelvis joint (the spine bends; on HDM05 a
  // SpineMid-based frame leaves 11-23 deg of thigh residual, this one 2-7).
  const Eigen::Matrix3d pelvis =
      frame(P(ix.hip[0]) - P(ix.hip[1]), P(ix.spine_base) - 0.5 * (P(ix.hip[0]) + P(ix.hip[1])));
  for (int s = 0; s < 2; ++s) {
    const double lateral = s == 0 ? 1.0 : -1.0;  // the rest direction of a T-pose arm: outwards
    const Vector3d upper = unit(thorax * (P(ix.elbow[s]) - P(ix.shoulder[s])));
    const Vector3d fore = unit(thorax * (P(ix.wrist[s]) - P(ix.elbow[s])));
    const Vector3d hinge_raw = upper.cross(fore);
    const double bent = strength(hinge_raw.norm());
    const Vector3d hinge = unit(hinge_raw);
    put(upper, out);
    put(bent * hinge, out);
    // The rest reference about the upper arm: forward, carried along the swing from the rest
    // direction, as the swing-twist labels measure it.
    const Vector3d rest_ref = swing(Vector3d(lateral, 0, 0), upper, Vector3d(0, 0, 1));
    angle_about(upper, rest_ref, hinge, bent, out);  // upper-arm twist: the hinge normal
    // Forearm twist: the hand plane (hand tip, thumb) with the hand's own bend swung out,
    // against the upper arm's direction seen across the forearm (fixed in the forearm's frame).
    const Vector3d hand = unit(thorax * (P(ix.hand_tip[s]) - P(ix.wrist[s])));
    const Vector3d thumb = thorax * (P(ix.thumb[s]) - P(ix.wrist[s]));
    const Vector3d thumb_across = perp(thumb, hand);
    const double spread = strength(thumb_across.norm() / std::max(1e-12, thumb.norm()));
    const Vector3d ref = perp(upper, fore);
    angle_about(fore, ref, swing(hand, fore, thumb_across), bent * spread, out);
    const Vector3d a = unit(ref), b = fore.cross(a);
    put(Vector3d(hand.dot(fore), hand.dot(a), hand.dot(b)), out);
    *out++ = float(std::isfinite(upper.dot(fore)) ? upper.dot(fore) : 0.0);
    // Arm total twist (upper arm + forearm): the hand plane swung onto the upper arm against the
    // rest reference; defined with a straight elbow too, where the split is not.
    angle_about(upper, rest_ref, swing(hand, upper, thumb_across), spread, out);
  }
  for (int s = 0; s < 2; ++s) {
    // The thigh's rest direction: 20 deg outwards from straight down, as Acclaim/CMU skeletons
    // (HDM05) define it; the swing is measured from there like the labels' (a straight-down
    // reference leaves swing-dependent errors of 10+ deg in kicks and squats).
    const double out_sine = std::sin(20.0 * 3.14159265358979323846 / 180.0);
    const Vector3d rest(s == 0 ? out_sine : -out_sine, -std::cos(20.0 * 3.14159265358979323846 / 180.0), 0);
    const Vector3d knee_rest = unit(perp(Vector3d::UnitX(), rest));
    const Vector3d thigh = unit(pelvis * (P(ix.knee[s]) - P(ix.hip[s])));
    const Vector3d shank = unit(pelvis * (P(ix.ankle[s]) - P(ix.knee[s])));
    const Vector3d foot = pelvis * (P(ix.foot[s]) - P(ix.ankle[s]));
    const Vector3d hinge_raw = thigh.cross(shank);
    const double bent = strength(hinge_raw.norm());
    const Vector3d hinge = unit(hinge_raw);
    put(thigh, out);
    put(bent * hinge, out);
    angle_about(thigh, swing(rest, thigh, knee_rest), hinge, bent, out);
    const Vector3d foot_across = perp(foot, thigh);
    const double spread = strength(foot_across.norm() / std::max(1e-12, foot.norm()));
    angle_about(thigh, swing(rest, thigh, Vector3d(0, 0, 1)), foot_across, spread, out);
  }
}

std::vector<TwistChain> twist_chains(const data::KeypointSet& set, const LimbFeatureIndex& ix) {
  auto below = [&](int top) {
    std::vector<int> out, todo{top};
    while (!todo.empty()) {
      const int k = todo.back();
      todo.pop_back();
      for (const auto& [parent, child] : set.edges)
        if (parent == k && std::find(out.begin(), out.end(), child) == out.end()) {
          out.push_back(child);
          todo.push_back(child);
        }
    }
    return out;
  };
  std::vector<TwistChain> c;
  for (int s = 0; s < 2; ++s) {
    c.push_back({s, ix.shoulder[s], ix.elbow[s], below(ix.elbow[s])});
    c.push_back({2 + s, ix.elbow[s], ix.wrist[s], below(ix.wrist[s])});
    c.push_back({4 + s, ix.hip[s], ix.knee[s], below(ix.knee[s])});
  }
  for (const TwistChain& t : c)
    if (t.distal.empty())
      throw std::invalid_argument("augment.twist_deg: the keypoint set '" + set.name + "' has no edges below " +
                                  set.keypoints[size_t(t.to)].name + " (its \"edges\" must run parent -> child)");
  return c;
}

void apply_twist(const TwistChain& c, double angle, float* pos) {
  auto P = [&](int k) { return Vector3d(pos[3 * k], pos[3 * k + 1], pos[3 * k + 2]); };
  const Vector3d o = P(c.from), axis = unit(P(c.to) - o);
  if (axis.squaredNorm() == 0) return;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  for (const int k : c.distal) {
    const Vector3d q = o + R * (P(k) - o);
    for (int d = 0; d < 3; ++d) pos[3 * k + d] = float(q[d]);
  }
}

}  // namespace stickbot::train

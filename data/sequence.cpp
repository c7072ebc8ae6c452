#include "data/sequence.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "data/augment.h"
#include "data/error.h"
#include "data/fk.h"
#include "data/normalise.h"
#include "data/resample.h"
#include "data/rotation.h"
#include "data/savgol.h"

namespace stickbot::data {

namespace {

std::vector<float> to_float(const std::vector<Eigen::Vector3d>& v) {
  std::vector<float> o(v.size() * 3);
  for (size_t i = 0; i < v.size(); ++i)
    for (int a = 0; a < 3; ++a) o[i * 3 + a] = float(v[i][a]);
  return o;
}

std::vector<float> to_float(const std::vector<double>& v) { return std::vector<float>(v.begin(), v.end()); }

uint64_t name_seed(uint64_t seed, const std::string& name) { return seed * 0x9E3779B97F4A7C15ull ^ std::hash<std::string>{}(name); }

// Frames in which a camera does not see some finite keypoint (behind it or far outside its view:
// project() gives NaN, and lift/rot2d skip those frames), and whether any keypoint is behind it.
// kp, px: T x K.
struct Unseen {
  int frames = 0;
  bool behind = false;
};
Unseen unseen_frames(const Camera& c, const std::vector<Eigen::Vector3d>& kp, const std::vector<Eigen::Vector2d>& px, int T,
                     int K) {
  Unseen u;
  for (int t = 0; t < T; ++t) {
    bool miss = false;
    for (int k = 0; k < K; ++k) {
      const size_t i = size_t(t) * size_t(K) + size_t(k);
      if (!kp[i].allFinite() || px[i].allFinite()) continue;
      miss = true;
      u.behind |= to_camera(c, kp[i]).z() <= 0;  // behind implies unseen: only unseen points can be
    }
    u.frames += miss;
  }
  return u;
}

// The part shared by skeletal and marker sources, from keypoints at the source rate on.
void finish(Sequence& s, std::vector<Eigen::Vector3d> kp, double fps_src, const SequenceOptions& o, const Labels* labels) {
  const int K = o.set.size();
  const int T0 = int(kp.size() / size_t(K));
  s.source_fps = fps_src;
  s.source_frames = T0;
  s.keypoint_names = o.set.names();
  s.keypoint_set = o.set.name;
  s.map = o.map.name;
  std::vector<uint8_t> flags;
  s.gaps = fill_gaps(kp, T0, K, o.max_gap, &flags);
  if (s.gaps.long_gaps || s.gaps.edge_gaps)
    s.warnings.push_back(s.meta.source + ": " + std::to_string(s.gaps.long_gaps + s.gaps.edge_gaps) +
                         " keypoint gaps left unfilled (longest " + std::to_string(s.gaps.longest_gap) + " frames)");
  if (o.savgol_window > 0) savgol_points(kp, T0, K, o.savgol_window, o.savgol_order);
  const double fps = o.fps > 0 ? o.fps : fps_src;
  s.fps = fps;
  std::vector<Eigen::Vector3d> kpr;
  resample_points(kp, T0, K, fps_src, fps, kpr);
  const int T = resampled_frames(T0, fps_src, fps);
  s.frames = T;
  resample_mask(flags, T0, K, fps_src, fps, s.keypoint_flags);
  const int up = axis_index(s.meta.up_axis);
  // root-relative and normalised
  std::vector<Eigen::Vector3d> root(kpr.size()), norm;
  Eigen::Vector3d centre_sum = Eigen::Vector3d::Zero();
  int centre_n = 0;
  double floor = INFINITY;
  for (int t = 0; t < T; ++t) {
    const Eigen::Vector3d o3 = pelvis_centre(kpr.data() + size_t(t) * K, o.set);
    if (o3.allFinite()) {
      centre_sum += o3;
      ++centre_n;
    }
    for (int k = 0; k < K; ++k) {
      const Eigen::Vector3d& p = kpr[size_t(t) * K + k];
      root[size_t(t) * K + k] = p - o3;
      if (p.allFinite()) floor = std::min(floor, p[up]);
    }
  }
  s.norm_scale = normalise_stones(kpr, T, o.set, up, o.scale_normalise, norm).scale;
  s.keypoints3d = to_float(kpr);
  s.keypoints3d_root = to_float(root);
  s.keypoints3d_norm = to_float(norm);
  // labels
  if (labels) {
    s.has_labels = true;
    std::vector<double> tmp;
    resample_angles(labels->twist, T0, kLimbs, fps_src, fps, tmp);
    s.twist = to_float(tmp);
    resample_linear(labels->flexion, T0, 4, fps_src, fps, tmp);
    s.flexion = to_float(tmp);
    resample_angles(labels->arm_total, T0, 2, fps_src, fps, tmp);
    s.arm_total_twist = to_float(tmp);
    resample_mask(labels->mask, T0, kLimbs, fps_src, fps, s.twist_mask);
    std::vector<Eigen::Quaterniond> q(size_t(T0) * kLimbs), qr;
    for (size_t i = 0; i < q.size(); ++i) q[i] = Eigen::Quaterniond(Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(labels->rotation.data() + i * 9));
    resample_rotations(q, T0, kLimbs, fps_src, fps, qr);
    s.segment_rotation.resize(qr.size() * 9);
    s.segment_rot6d.resize(qr.size() * 6);
    for (size_t i = 0; i < qr.size(); ++i) {
      const Eigen::Matrix3d R = qr[i].normalized().toRotationMatrix();
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) s.segment_rotation[i * 9 + a * 3 + b] = float(R(a, b));
      for (int a = 0; a < 3; ++a) {
        s.segment_rot6d[i * 6 + a] = float(R(a, 0));
        s.segment_rot6d[i * 6 + 3 + a] = float(R(a, 1));
      }
    }
    // keypoint gaps make the labels of the limbs unreliable too
    for (int t = 0; t < T; ++t)
      for (int k = 0; k < K; ++k)
        if (s.keypoint_flags[size_t(t) * K + k])
          for (int l = 0; l < kLimbs; ++l) s.twist_mask[size_t(t) * kLimbs + l] |= kMaskMissing;
  }
  // cameras
  std::vector<Camera> cams;
  if (!o.real_cameras.empty()) {
    cams = o.real_cameras;
    for (auto& c : cams) c.T *= o.camera_metres_per_unit;
  } else {
    const Eigen::Vector3d target = centre_n ? Eigen::Vector3d(centre_sum / centre_n) : Eigen::Vector3d::Zero();
    cams = sample_virtual_cameras(target, up, std::isfinite(floor) ? floor : 0.0, o.virtual_cameras, name_seed(o.seed, s.meta.name));
  }
  std::mt19937_64 rng(name_seed(o.seed + 1, s.meta.name));
  std::vector<Eigen::Vector2d> px(kpr.size());
  std::string unseen;  // cameras that miss the person in some frames
  for (const Camera& c : cams) {
    SequenceCamera sc;
    sc.camera = c;
    project(c, kpr.data(), kpr.size(), px.data());
    const Unseen u = unseen_frames(c, kpr, px, T, K);
    if (u.frames)
      unseen += (unseen.empty() ? "" : ", ") + c.name + " " + std::to_string(u.frames) +
                (u.behind ? " (the person passes behind it)" : "");
    add_pixel_noise(px.data(), px.size(), o.noise_px, rng);
    drop_keypoints(px.data(), px.size(), o.dropout, rng);
    sc.keypoints2d.resize(px.size() * 2);
    sc.keypoints3d_cam.resize(px.size() * 3);
    for (size_t i = 0; i < px.size(); ++i) {
      sc.keypoints2d[i * 2] = float(px[i].x());
      sc.keypoints2d[i * 2 + 1] = float(px[i].y());
      const Eigen::Vector3d xc = to_camera(c, kpr[i]);
      for (int a = 0; a < 3; ++a) sc.keypoints3d_cam[i * 3 + a] = float(xc[a]);
    }
    s.cameras.push_back(std::move(sc));
  }
  // Virtual cameras stand 3-5 m from the clip's mean pelvis: a clip that travels far walks past them.
  if (!unseen.empty())
    s.warnings.push_back(s.meta.source + ": frames of " + std::to_string(T) + " in which a camera does not see the whole "
                         "person (behind it or far outside its view): " + unseen +
                         "; their 2D is missing and lift/rot2d skip them" +
                         (o.real_cameras.empty() ? ". The clip travels far from its centre: use a larger --camera-distance" : ""));
}

}  // namespace

Motion resample_motion(const Motion& m, double fps_out) {
  if (!(fps_out > 0) || std::abs(fps_out - m.fps) < 1e-9) return m;
  Motion r;
  const int T = resampled_frames(m.frames, m.fps, fps_out);
  r.fps = fps_out;
  r.frames = T;
  r.joints = m.joints;
  resample_rotations(m.rotation, m.frames, m.joints, m.fps, fps_out, r.rotation);
  auto lin = [&](const std::vector<Eigen::Vector3d>& in, int C, std::vector<Eigen::Vector3d>& out) {
    std::vector<double> flat(in.size() * 3), o;
    for (size_t i = 0; i < in.size(); ++i)
      for (int a = 0; a < 3; ++a) flat[i * 3 + a] = in[i][a];
    resample_linear(flat, m.frames, C * 3, m.fps, fps_out, o);
    out.resize(o.size() / 3);
    for (size_t i = 0; i < out.size(); ++i) out[i] = Eigen::Vector3d(o[i * 3], o[i * 3 + 1], o[i * 3 + 2]);
  };
  lin(m.root_translation, 1, r.root_translation);
  if (!m.joint_translation.empty()) lin(m.joint_translation, m.joints, r.joint_translation);
  return r;
}

Sequence make_sequence(const SkeletalClip& clip, const SequenceOptions& o, const SequenceMeta& meta) {
  Sequence s;
  s.meta = meta;
  s.twist_method = o.twist == TwistMethod::SwingTwist ? "swing_twist" : "stones_projection";
  if (o.map.identity) fail(meta.source + ": --map none only works for marker tables; a skeleton needs a map (e.g. --map acclaim)");
  const std::vector<KeypointRule> rules = resolve_keypoints(o.set, o.map, clip.skeleton);
  Poses poses = forward_kinematics(clip.skeleton, clip.motion);
  Labels labels;
  Motion fixed;  // the motion with hand flips undone, when there were any
  const Motion* motion = &clip.motion;
  const bool with_labels = o.map.has_limbs;
  if (with_labels) {
    const LabelSetup setup = setup_labels(clip.skeleton, o.map);
    compute_labels(setup, poses, o.twist, labels);
    const std::vector<double> raw = labels.twist;
    s.jumps = repair_discontinuities(labels, clip.motion.fps, o.jumps);
    if (o.jumps.repair && o.jumps.arm_branches) {
      const auto arms = repair_arm_branches(labels, clip.motion.fps, o.jumps);
      s.jumps.arms = arms;
      // Frames whose forearm twist ended half a turn from the source's while the upper arm's did
      // not: the hand is turned about the forearm in the source. Turn it back in the motion
      // (segment frame * pi about the forearm's long axis, so the hand, fingers and thumb move
      // with the label) and compute everything again from the fixed motion.
      std::vector<std::pair<int, int>> turned;  // (frame, side)
      for (int side = 0; side < 2; ++side)
        for (int t = 0; t < labels.frames; ++t) {
          const size_t u = size_t(t) * kLimbs + side, f = u + 2;
          const double df = wrap_angle(labels.twist[f] - raw[f]), du = wrap_angle(labels.twist[u] - raw[u]);
          if (std::abs(df) > kPi / 2 && std::abs(du) < kPi / 2) turned.emplace_back(t, side);
        }
      if (!turned.empty()) {
        fixed = clip.motion;
        for (const auto& [t, side] : turned) {
          const int l = 2 + side;
          const Eigen::Quaterniond half(Eigen::AngleAxisd(kPi, setup.axis_local[size_t(l)]));
          fixed.at(t, setup.limbs[size_t(l)].segment) = (fixed.at(t, setup.limbs[size_t(l)].segment) * half).normalized();
        }
        motion = &fixed;
        forward_kinematics(clip.skeleton, fixed, poses);
        compute_labels(setup, poses, o.twist, labels);
        s.jumps = repair_discontinuities(labels, clip.motion.fps, o.jumps);
        repair_arm_branches(labels, clip.motion.fps, o.jumps);  // the (pi, pi) trades again
        s.jumps.arms = arms;
        for (const auto& [t, side] : turned) labels.mask[size_t(t) * kLimbs + 2 + side] |= kMaskRepaired;
      }
    }
  }
  std::vector<Eigen::Vector3d> kp;
  keypoints_from_poses(poses, rules, kp);
  finish(s, std::move(kp), clip.motion.fps, o, with_labels ? &labels : nullptr);
  if (o.store_motion) {
    s.has_motion = true;
    s.skeleton = clip.skeleton;
    s.motion = resample_motion(*motion, s.fps);
  }
  return s;
}

Sequence make_sequence(const MarkerTable& m, const SequenceOptions& o, const SequenceMeta& meta) {
  Sequence s;
  s.meta = meta;
  s.twist_method = "none";
  const std::vector<KeypointRule> rules = resolve_keypoints(o.set, o.map, m);
  std::vector<Eigen::Vector3d> kp;
  keypoints_from_markers(m, rules, kp);
  finish(s, std::move(kp), m.rate, o, nullptr);
  return s;
}

}  // namespace stickbot::data

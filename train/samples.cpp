#include "train/samples.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "data/dataset.h"
#include "data/labels.h"
#include "data/normalise.h"
#include "nn/loss.h"
#include "nn/model_io.h"

namespace stickbot::train {

namespace {

constexpr int kLimbs = 8;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

bool is_arm(int limb) { return limb < 4; }

// Median distance pelvis -> neck-ish keypoint over the frames, for "torso" scaling.
double median_torso(const std::vector<float>& kp3, int T, int K, const data::KeypointSet& set) {
  int top = set.find("SpineShoulder");
  if (top < 0) top = set.find("Thorax");
  if (top < 0) top = set.find("Neck");
  if (top < 0) return 1.0;
  std::vector<double> d;
  for (int t = 0; t < T; ++t) {
    const float* f = &kp3[size_t(t) * K * 3];
    std::vector<Eigen::Vector3d> frame(static_cast<size_t>(K));
    for (int k = 0; k < K; ++k) frame[size_t(k)] = Eigen::Vector3d(f[3 * k], f[3 * k + 1], f[3 * k + 2]);
    const double v = (frame[size_t(top)] - data::pelvis_centre(frame.data(), set)).norm();
    if (std::isfinite(v) && v > 0) d.push_back(v);
  }
  if (d.empty()) return 1.0;
  std::nth_element(d.begin(), d.begin() + long(d.size() / 2), d.end());
  return d[d.size() / 2];
}

constexpr int kMaxBoneGroups = 64;

// The bone augmentation's tree: breadth first over the set's edges from the origin (or the left
// hip when the origin is the mid-hips). Every keypoint must hang from it.
void bone_tree(SampleSet& s) {
  const int K = s.set.size();
  const int start = s.set.origin >= 0 ? s.set.origin : s.set.left_hip;
  std::vector<int> parent(size_t(K), -2), group_of(size_t(K), -1), queue{start};
  parent[size_t(start)] = -1;
  for (size_t i = 0; i < queue.size(); ++i)
    for (const auto& [a, b] : s.set.edges) {
      const int u = queue[i], v = a == u ? b : b == u ? a : -1;
      if (v < 0 || parent[size_t(v)] != -2) continue;
      parent[size_t(v)] = u;
      queue.push_back(v);
    }
  if (int(queue.size()) != K)
    throw std::invalid_argument("augment.bone_scale: the edges of keypoint set '" + s.set.name +
                                "' do not connect every keypoint to its origin");
  int groups = 0;
  for (size_t i = 1; i < queue.size(); ++i) {
    const int k = queue[i], m = s.set.mirror[size_t(k)];
    if (group_of[size_t(m)] < 0) group_of[size_t(m)] = groups++;
    group_of[size_t(k)] = group_of[size_t(m)];
    s.bone_child.push_back(k);
    s.bone_parent.push_back(parent[size_t(k)]);
    s.bone_group.push_back(group_of[size_t(k)]);
  }
  if (groups > kMaxBoneGroups) throw std::invalid_argument("augment.bone_scale: keypoint set has too many bones");
}

}  // namespace

std::vector<std::string> dataset_subjects(const std::vector<std::string>& datasets) {
  std::set<std::string> s;
  for (const std::string& path : datasets)
    for (const std::string& name : data::list_sequences(path))
      s.insert(data::read_sequence(path, name, false, false).meta.subject);
  return {s.begin(), s.end()};
}

SampleSet load_samples(const std::vector<std::string>& datasets, const std::vector<std::string>& subjects,
                       const RunConfig& cfg) {
  if (datasets.empty()) throw std::invalid_argument("no dataset given (--data)");
  SampleSet s;
  s.task = cfg.task;
  s.window = cfg.window;
  s.lag = cfg.lag;
  s.test_flip = cfg.test_flip;
  s.sincos = cfg.sincos;
  s.velocities = cfg.velocities;
  s.limb_frames = cfg.limb_frames;
  const bool cams = task_uses_cameras(cfg.task);
  const std::set<std::string> want(subjects.begin(), subjects.end());
  std::set<std::string> seen_subjects, all_subjects;

  struct Stream {
    int seq;
    int cam;  // -1: the 3D keypoints
  };
  std::vector<data::Sequence> seqs;
  std::string set_name;
  for (const std::string& path : datasets) {
    const data::DatasetAttrs attrs = data::read_dataset_attrs(path);
    if (set_name.empty()) {
      set_name = attrs.keypoint_set;
      s.keypoint_names = attrs.keypoint_names;
      s.limb_names = attrs.limb_names;
    } else if (attrs.keypoint_set != set_name) {
      throw std::invalid_argument(path + ": keypoint set '" + attrs.keypoint_set + "' differs from '" + set_name +
                                  "' of the first dataset");
    }
    for (const std::string& name : data::list_sequences(path)) {
      const data::Sequence head = data::read_sequence(path, name, false, false);
      all_subjects.insert(head.meta.subject);
      if (!want.empty() && !want.count(head.meta.subject)) continue;
      seen_subjects.insert(head.meta.subject);
      data::Sequence q = data::read_sequence(path, name, cams, false);
      if (cfg.task != Task::Lift && !q.has_labels)
        throw std::invalid_argument(path + ": sequence " + name + " has no twist labels (task " + task_name(cfg.task) +
                                    " needs a skeletal source with a limb map)");
      if (cams && q.cameras.empty())
        throw std::invalid_argument(path + ": sequence " + name + " has no cameras (task " + task_name(cfg.task) +
                                    " needs 2D views: build with --cameras N or --camera-file)");
      seqs.push_back(std::move(q));
    }
  }
  for (const std::string& w : want)
    if (!seen_subjects.count(w)) {
      std::string avail;
      for (const auto& a : all_subjects) avail += (avail.empty() ? "" : ", ") + a;
      throw std::invalid_argument("subject '" + w + "' is not in the data (available: " + avail + ")");
    }
  if (seqs.empty()) throw std::invalid_argument("no sequences for the requested subjects");
  s.set = data::load_keypoint_set(set_name);
  const int K = int(s.keypoint_names.size());
  if (s.set.size() != K) throw std::invalid_argument("keypoint set '" + set_name + "' in models/ does not match the dataset");
  s.root = s.set.origin;
  if (s.limb_frames || cfg.twist_deg > 0) s.limb_index = LimbFeatureIndex::from(s.set);
  if (cfg.twist_deg > 0) s.twist_chains = twist_chains(s.set, s.limb_index);

  // Streams and sizes.
  std::vector<Stream> streams;
  int64_t F = 0;
  for (size_t q = 0; q < seqs.size(); ++q) {
    s.seqs.push_back({seqs[q].meta.name, seqs[q].meta.subject, seqs[q].meta.action});
    if (cams)
      for (size_t c = 0; c < seqs[q].cameras.size(); ++c) streams.push_back({int(q), int(c)});
    else
      streams.push_back({int(q), -1});
    F += int64_t(seqs[q].frames) * (cams ? int64_t(seqs[q].cameras.size()) : 1);
  }
  s.dim = K * (cams ? 2 : 3);
  const bool angles = cfg.task != Task::Lift;
  s.out = angles ? (cfg.sincos ? 2 * kLimbs : kLimbs) : (K - (s.root >= 0 ? 1 : 0)) * 3;
  s.P.resize(s.dim, F);
  s.Y.resize(s.out, F);
  s.W.setOnes(s.out, F);
  s.twist.setConstant(kLimbs, angles ? F : 0, kNaN);
  s.flexion.setConstant(4, angles ? F : 0, kNaN);
  s.arm_total_twist.setConstant(2, angles ? F : 0, kNaN);
  s.TW.setZero(2, cfg.straight_total ? F : 0);
  s.root_relative_2d = cfg.root_relative_2d;
  const bool reproject = cfg.view_deg > 0 || cfg.bone_scale > 0;
  s.C3.resize(reproject ? 3 * K : 0, reproject ? F : 0);
  if (cfg.bone_scale > 0) bone_tree(s);
  s.frame_stream.resize(size_t(F));
  s.frame_seq.resize(size_t(F));
  s.frame_index.resize(size_t(F));

  int64_t g = 0;
  for (size_t si = 0; si < streams.size(); ++si) {
    const Stream& st = streams[si];
    const data::Sequence& q = seqs[size_t(st.seq)];
    const int T = q.frames;
    s.stream_start.push_back(g);
    s.stream_cx.push_back(st.cam >= 0 ? q.cameras[size_t(st.cam)].camera.c[0] : 0.0);
    s.stream_camera.push_back(st.cam >= 0 ? q.cameras[size_t(st.cam)].camera.name : "");
    if (s.C3.size()) s.stream_cam.push_back(q.cameras[size_t(st.cam)].camera);
    const double scale = (!cams && cfg.scale == "torso") ? median_torso(q.keypoints3d_norm, T, K, s.set) : 1.0;
    for (int t = 0; t < T; ++t, ++g) {
      s.frame_stream[size_t(g)] = int(si);
      s.frame_seq[size_t(g)] = st.seq;
      s.frame_index[size_t(g)] = t;
      // Inputs.
      if (st.cam < 0) {
        const float* f = &q.keypoints3d_norm[size_t(t) * K * 3];
        for (int i = 0; i < K * 3; ++i) s.P(i, g) = float(f[i] / scale);
      } else {
        if (s.C3.size())
          for (int i = 0; i < 3 * K; ++i) s.C3(i, g) = q.cameras[size_t(st.cam)].keypoints3d_cam[size_t(t) * K * 3 + size_t(i)];
        const float* f = &q.cameras[size_t(st.cam)].keypoints2d[size_t(t) * K * 2];
        const float ru = s.root >= 0 ? f[2 * s.root] : 0.f, rv = s.root >= 0 ? f[2 * s.root + 1] : 0.f;
        for (int k = 0; k < K; ++k) {
          s.P(2 * k, g) = cfg.root_relative_2d ? f[2 * k] - ru : f[2 * k];
          s.P(2 * k + 1, g) = cfg.root_relative_2d ? f[2 * k + 1] - rv : f[2 * k + 1];
        }
      }
      // Targets.
      if (angles) {
        for (int l = 0; l < kLimbs; ++l) {
          const float a = q.twist[size_t(t) * kLimbs + l];
          const uint8_t m = q.twist_mask[size_t(t) * kLimbs + l];
          float w = std::isfinite(a) ? 1.f : 0.f;
          if (cfg.mask_jumps && (m & data::kMaskJump)) w = 0;
          if (cfg.mask_missing && (m & data::kMaskMissing)) w = 0;
          if (cfg.mask_singular && is_arm(l) && (m & data::kMaskSingular)) w = 0;
          const float av = std::isfinite(a) ? a : 0.f;
          s.twist(l, g) = a;
          if (cfg.sincos) {
            s.Y(2 * l, g) = std::sin(av);
            s.Y(2 * l + 1, g) = std::cos(av);
            s.W(2 * l, g) = s.W(2 * l + 1, g) = w;
          } else {
            s.Y(l, g) = av;
            s.W(l, g) = w;
          }
        }
        for (int i = 0; i < 4; ++i) s.flexion(i, g) = q.flexion[size_t(t) * 4 + i];
        for (int i = 0; i < 2; ++i) s.arm_total_twist(i, g) = q.arm_total_twist[size_t(t) * 2 + i];
        if (cfg.straight_total)
          for (int side = 0; side < 2; ++side) {
            const uint8_t mu = q.twist_mask[size_t(t) * kLimbs + side], mf = q.twist_mask[size_t(t) * kLimbs + 2 + side];
            const uint8_t bad = data::kMaskJump | data::kMaskMissing;
            s.TW(side, g) = std::isfinite(s.arm_total_twist(side, g)) && (mu & data::kMaskSingular) &&
                                    (mf & data::kMaskSingular) && !(mu & bad) && !(mf & bad)
                                ? 1.f
                                : 0.f;
          }
      } else {
        const float* c3 = &q.cameras[size_t(st.cam)].keypoints3d_cam[size_t(t) * K * 3];
        std::vector<Eigen::Vector3d> frame(static_cast<size_t>(K));
        for (int k = 0; k < K; ++k) frame[size_t(k)] = Eigen::Vector3d(c3[3 * k], c3[3 * k + 1], c3[3 * k + 2]);
        const Eigen::Vector3d root = data::pelvis_centre(frame.data(), s.set);
        int r = 0;
        for (int k = 0; k < K; ++k) {
          if (k == s.root) continue;
          for (int d = 0; d < 3; ++d) s.Y(3 * r + d, g) = float(frame[size_t(k)][d] - root[d]);
          ++r;
        }
      }
    }
  }
  // Usable samples: the window's frames and the target are finite (masked labels are fine).
  std::vector<char> finite(static_cast<size_t>(F));
  for (int64_t f = 0; f < F; ++f) finite[size_t(f)] = s.P.col(f).allFinite() && (angles || s.Y.col(f).allFinite());
  for (int64_t f = 0; f < F; ++f) {
    const int64_t start = s.stream_start[size_t(s.frame_stream[size_t(f)])];
    bool ok = true;
    for (int j = 0; j < s.window && ok; ++j) ok = finite[size_t(s.window_frame(f, j))] != 0;
    if (ok && s.velocities) ok = finite[size_t(std::max(start, s.window_frame(f, 0) - 1))] != 0;
    if (ok && angles) ok = s.W.col(f).sum() > 0;  // at least one usable label
    if (ok) s.samples.push_back(f);
    else ++s.dropped_nonfinite;
  }
  if (s.samples.empty()) throw std::invalid_argument("no usable samples (every frame has missing keypoints or labels)");
  // Non-finite inputs of frames that are never used must not poison batch statistics.
  for (int64_t f = 0; f < F; ++f)
    if (!finite[size_t(f)]) s.P.col(f).setZero();
  return s;
}

Augment augment_from(const RunConfig& c) {
  Augment a;
  a.mirror = c.mirror;
  a.scale_min = c.scale_min;
  a.scale_max = c.scale_max;
  a.noise = c.noise;
  a.yaw_rad = c.yaw_deg * M_PI / 180;
  a.twist_rad = c.twist_deg * M_PI / 180;
  a.twist_p = c.twist_p;
  a.view_rad = c.view_deg * M_PI / 180;
  a.bone_scale = c.bone_scale;
  return a;
}

namespace {

// Window features of sample frame g into column block xb (features x window), raw units.
// Augmentation parameters are per sample: mirror, scale, yaw, noise from rng.
struct SampleAug {
  bool mirror = false, twist = false, view = false, bones = false;  // view: project again
  double scale = 1, cos_yaw = 1, sin_yaw = 0;
  double turn[kLimbs] = {};  // twist augmentation per limb, radians
  Eigen::Matrix3d view_R = Eigen::Matrix3d::Identity();  // view augmentation: camera-frame turn
  double bone[kMaxBoneGroups] = {};  // bone augmentation: length factor per bone group
};

// Frame f's camera-frame keypoints as the view and bone augmentations change them: each bone
// scaled by its group's factor (the tree's root stays), then the body turned by a.view_R about
// its own pelvis (the person faces another way along the same path; turning a window's frames
// about one pivot would swing a fast walker's other frames metres away, behind the camera).
void reshaped(const SampleSet& s, int64_t f, const SampleAug& a, std::vector<Eigen::Vector3d>& pts) {
  const int K = int(s.keypoint_names.size());
  pts.resize(size_t(K));
  for (int k = 0; k < K; ++k) pts[size_t(k)] = Eigen::Vector3d(s.C3(3 * k, f), s.C3(3 * k + 1, f), s.C3(3 * k + 2, f));
  if (a.bones) {
    thread_local std::vector<Eigen::Vector3d> src;
    src = pts;
    for (size_t i = 0; i < s.bone_child.size(); ++i) {
      const int c = s.bone_child[i], p = s.bone_parent[i];
      pts[size_t(c)] = pts[size_t(p)] + a.bone[s.bone_group[i]] * (src[size_t(c)] - src[size_t(p)]);
    }
  }
  const Eigen::Vector3d pivot = data::pelvis_centre(pts.data(), s.set);
  for (auto& p : pts) p = pivot + a.view_R * (p - pivot);
}

// The reshaped frame's 2D keypoints: projected with the stream's camera (distortion included),
// root-relative when the set is. A frame that still projects to a non-finite point keeps its
// source 2D. out: K x 2.
void turned_view(const SampleSet& s, int64_t f, const SampleAug& a, double* out) {
  const int K = int(s.keypoint_names.size());
  thread_local std::vector<Eigen::Vector3d> pts;
  thread_local std::vector<Eigen::Vector2d> px;
  px.resize(size_t(K));
  reshaped(s, f, a, pts);
  data::Camera cam = s.stream_cam[size_t(s.frame_stream[size_t(f)])];
  cam.R.setIdentity();  // the points are in the camera's frame already
  cam.T.setZero();
  data::project(cam, pts.data(), pts.size(), px.data());
  bool finite = true;
  for (const auto& p : px) finite = finite && p.allFinite();
  if (!finite) {
    for (int i = 0; i < 2 * K; ++i) out[i] = s.P(i, f);
    return;
  }
  for (int k = 0; k < K; ++k) {
    const Eigen::Vector2d r = s.root_relative_2d && s.root >= 0 ? px[size_t(s.root)] : Eigen::Vector2d::Zero();
    out[2 * k] = px[size_t(k)].x() - r.x();
    out[2 * k + 1] = px[size_t(k)].y() - r.y();
  }
}

void frame_features(const SampleSet& s, int64_t frame, int64_t prev, const SampleAug& a, const Augment* aug,
                    nn::Rng* rng, float* out) {
  const int K = int(s.keypoint_names.size());
  const bool three = s.dim == 3 * K;
  thread_local std::vector<double> view_px;  // 2D of the turned view, per frame written
  int64_t view_frame = -1;
  auto pos = [&](int64_t f, int k, int d) {
    const int src = a.mirror ? s.set.mirror[size_t(k)] : k;
    if (a.view && !three) {
      if (view_frame != f) {
        view_px.resize(size_t(2 * K));
        turned_view(s, f, a, view_px.data());
        view_frame = f;
      }
      return view_px[size_t(2 * src + d)];
    }
    return double(s.P(three ? 3 * src + d : 2 * src + d, f));
  };
  auto write = [&](int64_t f, float* dst) {
    if (three) {
      for (int k = 0; k < K; ++k) {
        double x = pos(f, k, 0), y = pos(f, k, 1), z = pos(f, k, 2);
        if (a.mirror) x = -x;  // +X is the body's right -> left axis (data/normalise.h)
        const double xr = a.cos_yaw * x + a.sin_yaw * z, zr = -a.sin_yaw * x + a.cos_yaw * z;  // about +Y (up)
        dst[3 * k] = float(a.scale * xr);
        dst[3 * k + 1] = float(a.scale * y);
        dst[3 * k + 2] = float(a.scale * zr);
      }
    } else {
      const double cx = s.stream_cx[size_t(s.frame_stream[size_t(f)])];
      // Scale about the root (or the image centre without one).
      const double ru = s.root >= 0 ? pos(f, s.root, 0) : cx, rv = s.root >= 0 ? pos(f, s.root, 1) : 0;
      for (int k = 0; k < K; ++k) {
        double u = pos(f, k, 0), v = pos(f, k, 1);
        double r_u = ru;
        if (a.mirror) { u = 2 * cx - u; r_u = 2 * cx - ru; }
        dst[2 * k] = float(r_u + a.scale * (u - r_u));
        dst[2 * k + 1] = float(rv + a.scale * (v - rv));
      }
    }
  };
  write(frame, out);
  if (a.twist)
    for (const TwistChain& c : s.twist_chains) apply_twist(c, a.turn[c.limb], out);
  if (aug && aug->noise > 0)
    for (int i = 0; i < s.dim; ++i) out[i] += float(aug->noise * rng->normal());
  if (s.velocities) {
    write(prev, out + s.dim);
    if (a.twist)
      for (const TwistChain& c : s.twist_chains) apply_twist(c, a.turn[c.limb], out + s.dim);
    for (int i = 0; i < s.dim; ++i) out[s.dim + i] = out[i] - out[s.dim + i];
  }
  if (s.limb_frames) limb_features(s.limb_index, out, out + (s.velocities ? 2 * s.dim : s.dim));
}

// The twist augmentation's turns added to one sample's angle targets (after mirroring: the
// positions were turned in the mirrored figure).
void turn_targets(const SampleSet& s, const double* turn, float* y) {
  for (int l = 0; l < kLimbs; ++l) {
    if (turn[l] == 0) continue;
    if (s.sincos) {
      const double sn = y[2 * l], cs = y[2 * l + 1], c = std::cos(turn[l]), si = std::sin(turn[l]);
      y[2 * l] = float(sn * c + cs * si);
      y[2 * l + 1] = float(cs * c - sn * si);
    } else {
      y[l] = float(nn::wrap_angle(double(y[l]) + turn[l]));
    }
  }
}

}  // namespace

void mirror_targets(const SampleSet& s, float* y, float* w) {
  if (s.task != Task::Lift) {
    const int per = s.sincos ? 2 : 1;
    for (int l = 0; l < kLimbs; l += 2)
      for (int c = 0; c < per; ++c) {
        std::swap(y[per * l + c], y[per * (l + 1) + c]);
        if (w) std::swap(w[per * l + c], w[per * (l + 1) + c]);
      }
    for (int l = 0; l < kLimbs; ++l) y[per * l] = -y[per * l];  // a mirrored twist turns the other way (sin too)
    return;
  }
  const int K = int(s.keypoint_names.size());
  thread_local std::vector<float> src;
  thread_local std::vector<int> row_of;
  src.assign(y, y + s.out);
  row_of.assign(static_cast<size_t>(K), -1);
  int r = 0;
  for (int k = 0; k < K; ++k)
    if (k != s.root) row_of[size_t(k)] = r++;
  for (int k = 0; k < K; ++k) {
    if (k == s.root) continue;
    const int m = s.set.mirror[size_t(k)];
    for (int d = 0; d < 3; ++d) y[3 * row_of[size_t(k)] + d] = src[size_t(3 * row_of[size_t(m)] + d)] * (d == 0 ? -1.f : 1.f);
  }
}

// GCC 12's loop vectoriser crashes (internal compiler error) on this function with AVX-512
// enabled; it gathers a few columns, so scalar loops cost nothing measurable.
__attribute__((optimize("no-tree-loop-vectorize")))
void make_batch(const SampleSet& s, const Normaliser& norm, const int64_t* idx, int64_t n, const Augment* aug,
                nn::Rng* rng, nn::Mat<float>& x, nn::Mat<float>& y, nn::Mat<float>& w, nn::Mat<float>* totals) {
  const int Fd = s.features_per_frame(), Wn = s.window;
  if (totals) nn::ensure_shape(*totals, 4, n);
  nn::ensure_shape(x, Fd, n * Wn);
  nn::ensure_shape(y, s.out, n);
  nn::ensure_shape(w, s.out, n);
  const bool angles = s.task != Task::Lift;
  for (int64_t i = 0; i < n; ++i) {
    const int64_t g = idx[i];
    const int64_t start = s.stream_start[size_t(s.frame_stream[size_t(g)])];
    SampleAug a;
    if (aug && rng) {
      a.mirror = aug->mirror && rng->uniform() < aug->mirror_p;
      a.scale = rng->uniform(aug->scale_min, aug->scale_max);
      if (aug->yaw_rad > 0) {
        const double yaw = rng->uniform(-aug->yaw_rad, aug->yaw_rad);
        a.cos_yaw = std::cos(yaw);
        a.sin_yaw = std::sin(yaw);
      }
      if (aug->view_rad > 0 && s.C3.size()) {
        a.view = true;
        a.view_R = Eigen::AngleAxisd(rng->uniform(-aug->view_rad, aug->view_rad), Eigen::Vector3d::UnitY()).toRotationMatrix();
      }
      if (aug->bone_scale > 0 && s.C3.size() && !s.bone_child.empty()) {
        a.view = a.bones = true;
        for (int b = 0; b < kMaxBoneGroups; ++b) a.bone[b] = rng->uniform(1 - aug->bone_scale, 1 + aug->bone_scale);
      }
      if (aug->twist_rad > 0 && rng->uniform() < aug->twist_p) {
        a.twist = true;
        for (const TwistChain& c : s.twist_chains) a.turn[c.limb] = rng->uniform(-aug->twist_rad, aug->twist_rad);
      }
    }
    for (int j = 0; j < Wn; ++j) {
      const int64_t f = s.window_frame(g, j);
      // a frame repeated past the stream's end stands still, as a repeated first frame does
      const int64_t prev = (j > 0 && f == s.window_frame(g, j - 1)) ? f : std::max(start, f - 1);
      frame_features(s, f, prev, a, aug, rng, x.col(i * Wn + j).data());
    }
    y.col(i) = s.Y.col(g);
    w.col(i) = s.W.col(g);
    if (a.bones && !angles) {  // root-relative camera-frame targets of the reshaped person
      thread_local std::vector<Eigen::Vector3d> pts;
      reshaped(s, g, a, pts);
      const Eigen::Vector3d root = data::pelvis_centre(pts.data(), s.set);
      for (int k = 0, r = 0; k < int(pts.size()); ++k)
        if (k != s.root) y.col(i).segment<3>(3 * r++) = (pts[size_t(k)] - root).cast<float>();
    } else if (a.view && !angles) {  // root-relative camera-frame targets turn with the person
      for (int r = 0; r + 2 < s.out; r += 3) y.col(i).segment<3>(r) = (a.view_R * y.col(i).segment<3>(r).cast<double>()).cast<float>();
    }
    if (a.mirror) mirror_targets(s, y.col(i).data(), w.col(i).data());
    if (a.twist) turn_targets(s, a.turn, y.col(i).data());
    if (totals) {
      for (int side = 0; side < 2; ++side) {
        const int from = a.mirror ? 1 - side : side;  // mirrored: the other arm, turning the other way
        const float t = s.arm_total_twist.cols() ? s.arm_total_twist(from, g) : kNaN;
        const float wt = s.TW.cols() ? s.TW(from, g) : 0.f;
        const double v = (a.mirror ? -double(t) : double(t)) + a.turn[side] + a.turn[2 + side];
        (*totals)(side, i) = std::isfinite(v) ? float(nn::wrap_angle(v)) : 0.f;
        (*totals)(2 + side, i) = std::isfinite(v) ? wt : 0.f;
      }
    }
    if (!angles && a.scale != 1) y.col(i) *= float(a.scale);  // a bigger person in the image is bigger in 3D
  }
  norm.apply_inputs(x);
  norm.apply_outputs(y);
}

Normaliser Normaliser::from_model(const nn::LoadedModelInfo& info, const std::string& path) {
  auto vec = [&](const char* k) {
    auto it = info.arrays.find(k);
    return it == info.arrays.end() ? nn::Vec<float>() : nn::Vec<float>(it->second.col(0).cast<float>());
  };
  Normaliser n;
  n.in_mean = vec("input_mean");
  n.in_std = vec("input_std");
  n.in_keep = vec("input_keep");
  n.out_mean = vec("output_mean");
  n.out_std = vec("output_std");
  if (n.in_mean.size() == 0) throw std::invalid_argument(path + ": no input statistics (not a stickbot training run?)");
  return n;
}

Normaliser Normaliser::fit(const SampleSet& s, bool outputs) {
  Normaliser n;
  const int Fd = s.features_per_frame();
  // Statistics over the samples' own frames (each frame once), features as make_batch makes them.
  nn::Vec<double> sum = nn::Vec<double>::Zero(Fd), sq = nn::Vec<double>::Zero(Fd);
  std::vector<float> buf(static_cast<size_t>(Fd));
  SampleAug none;
  for (const int64_t g : s.samples) {
    const int64_t start = s.stream_start[size_t(s.frame_stream[size_t(g)])];
    frame_features(s, g, std::max(start, g - 1), none, nullptr, nullptr, buf.data());
    for (int i = 0; i < Fd; ++i) {
      sum(i) += buf[size_t(i)];
      sq(i) += double(buf[size_t(i)]) * buf[size_t(i)];
    }
  }
  const double N = double(s.samples.size());
  n.in_mean = (sum / N).cast<float>();
  const nn::Vec<double> sd = (sq / N - (sum / N).cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  // A feature that never varies (the pelvis at the origin of the normalised frame) carries no
  // information: it is zeroed after normalisation. Features that vary little are divided by
  // at least a tenth of the typical feature's spread, so augmentation noise (metres or pixels,
  // the same for every coordinate) cannot blow up into huge z-scores.
  std::vector<double> sorted(sd.data(), sd.data() + sd.size());
  std::nth_element(sorted.begin(), sorted.begin() + long(sorted.size() / 2), sorted.end());
  const double typical = std::max(1e-9, sorted[sorted.size() / 2]);
  n.in_std = sd.cwiseMax(0.1 * typical).cast<float>();
  n.in_keep = (sd.array() > 1e-4 * typical).cast<float>().matrix();
  if (outputs) {
    nn::Vec<double> ys = nn::Vec<double>::Zero(s.out), yq = nn::Vec<double>::Zero(s.out);
    for (const int64_t g : s.samples) {
      ys += s.Y.col(g).cast<double>();
      yq += s.Y.col(g).cast<double>().cwiseAbs2();
    }
    n.out_mean = (ys / N).cast<float>();
    n.out_std = ((yq / N - (ys / N).cwiseAbs2()).cwiseMax(0.0).cwiseSqrt().cwiseMax(1e-6)).cast<float>();
  }
  return n;
}

void Normaliser::apply_inputs(nn::Mat<float>& x) const {
  if (in_keep.size() == in_mean.size())
    x = ((x.colwise() - in_mean).array().colwise() * (in_keep.array() / in_std.array())).matrix();
  else
    x = ((x.colwise() - in_mean).array().colwise() / in_std.array()).matrix();
}
void Normaliser::apply_outputs(nn::Mat<float>& y) const {
  if (out_mean.size()) y = ((y.colwise() - out_mean).array().colwise() / out_std.array()).matrix();
}
void Normaliser::invert_outputs(nn::Mat<float>& y) const {
  if (out_mean.size()) y = ((y.array().colwise() * out_std.array()).matrix().colwise() + out_mean);
}

void supervise_straight_totals(const SampleSet& s, const nn::Mat<float>& pred, const nn::Mat<float>& totals,
                               nn::Mat<float>& y, nn::Mat<float>& w) {
  auto angle = [&](int l, nn::Index i) {
    return s.sincos ? std::atan2(double(pred(2 * l, i)), double(pred(2 * l + 1, i))) : double(pred(l, i));
  };
  auto set = [&](int l, nn::Index i, double a, float wt) {
    if (s.sincos) {
      y(2 * l, i) = float(std::sin(a));
      y(2 * l + 1, i) = float(std::cos(a));
      w(2 * l, i) = w(2 * l + 1, i) = wt;
    } else {
      y(l, i) = float(nn::wrap_angle(a));
      w(l, i) = wt;
    }
  };
  for (nn::Index i = 0; i < pred.cols(); ++i)
    for (int side = 0; side < 2; ++side) {
      const float wt = totals(2 + side, i);
      if (wt <= 0) continue;
      const double t = totals(side, i), upper = angle(side, i), fore = angle(2 + side, i);
      set(side, i, t - fore, wt);
      set(2 + side, i, t - upper, wt);
    }
}

nn::Mat<float> decode_angles(const SampleSet& s, const nn::Mat<float>& out) {
  nn::Mat<float> a(kLimbs, out.cols());
  for (nn::Index i = 0; i < out.cols(); ++i)
    for (int l = 0; l < kLimbs; ++l)
      a(l, i) = s.sincos ? std::atan2(out(2 * l, i), out(2 * l + 1, i)) : nn::wrap_angle(out(l, i));
  return a;
}

}  // namespace stickbot::train

#include "data/export.h"

#include <charconv>
#include <cmath>
#include <map>
#include <set>

#include "data/atomic_file.h"
#include "data/bvh.h"
#include "data/dataset.h"
#include "data/error.h"
#include "data/fk.h"
#include "data/npz.h"
#include "data/sequence.h"

namespace stickbot::data {

namespace {

void num(std::string& o, double v) {
  if (!std::isfinite(v)) return;  // empty cell = missing
  char b[32];
  auto r = std::to_chars(b, b + 32, v);
  o.append(b, r.ptr);
}

std::vector<std::string> select(const std::string& path, const ExportOptions& o) {
  const auto all = list_sequences(path);
  std::set<std::string> want_seq(o.sequences.begin(), o.sequences.end()), want_sub(o.subjects.begin(), o.subjects.end());
  for (const auto& s : o.sequences)
    if (std::find(all.begin(), all.end(), s) == all.end()) fail(path + ": no sequence '" + s + "'");
  std::set<std::string> seen_subjects;
  std::vector<std::string> out;
  for (const auto& n : all) {
    if (!want_seq.empty() && !want_seq.count(n)) continue;
    if (!want_sub.empty()) {
      const Sequence s = read_sequence(path, n, false, false);
      seen_subjects.insert(s.meta.subject);
      if (!want_sub.count(s.meta.subject)) continue;
    }
    out.push_back(n);
  }
  for (const auto& s : o.subjects)
    if (!seen_subjects.count(s)) fail(path + ": no subject '" + s + "'");
  if (out.empty()) fail(path + ": the selection is empty");
  return out;
}

std::string dataset_csv(const std::string& path, const std::vector<std::string>& names, long& frames) {
  const DatasetAttrs a = read_dataset_attrs(path);
  std::string o = "sequence,subject,action,frame,time";
  for (const auto& k : a.keypoint_names) o += "," + k + "_x," + k + "_y," + k + "_z";
  for (const char* l : kLimbNames) o += std::string(",twist_") + l;
  for (const char* l : kLimbNames) o += std::string(",mask_") + l;
  o += ",flexion_elbow_l,flexion_elbow_r,flexion_knee_l,flexion_knee_r,arm_total_twist_left,arm_total_twist_right\n";
  for (const auto& n : names) {
    const Sequence s = read_sequence(path, n, false, false);
    const int K = s.K();
    for (int t = 0; t < s.frames; ++t, ++frames) {
      o += n + "," + s.meta.subject + "," + s.meta.action + "," + std::to_string(t) + ",";
      num(o, t / s.fps);
      for (int k = 0; k < K * 3; ++k) {
        o += ',';
        num(o, s.keypoints3d[size_t(t) * K * 3 + k]);
      }
      for (int l = 0; l < kLimbs; ++l) {
        o += ',';
        if (s.has_labels) num(o, s.twist[size_t(t) * kLimbs + l]);
      }
      for (int l = 0; l < kLimbs; ++l) o += "," + (s.has_labels ? std::to_string(s.twist_mask[size_t(t) * kLimbs + l]) : std::string());
      for (int i = 0; i < 4; ++i) {
        o += ',';
        if (s.has_labels) num(o, s.flexion[size_t(t) * 4 + i]);
      }
      for (int i = 0; i < 2; ++i) {
        o += ',';
        if (s.has_labels) num(o, s.arm_total_twist[size_t(t) * 2 + i]);
      }
      o += '\n';
    }
  }
  return o;
}

void dataset_npz(const std::string& path, const std::vector<std::string>& names, const std::string& out, long& frames) {
  const DatasetAttrs a = read_dataset_attrs(path);
  const size_t K = a.keypoint_names.size();
  std::vector<float> kp, kpr, kpn, tw, fl, at, r6, k2, k3c, cR, cT, cf, cc, ck, cp;
  std::vector<uint8_t> mask;
  std::vector<int32_t> seq_i, frame_i, subj_i, act_i;
  std::vector<std::string> subjects, actions;
  auto index_of = [](std::vector<std::string>& v, const std::string& s) {
    for (size_t i = 0; i < v.size(); ++i)
      if (v[i] == s) return int32_t(i);
    v.push_back(s);
    return int32_t(v.size() - 1);
  };
  int C = -1;
  bool same_cams = true;
  std::vector<Sequence> seqs;
  for (const auto& n : names) {
    seqs.push_back(read_sequence(path, n, true, false));
    const int c = int(seqs.back().cameras.size());
    if (C < 0) C = c;
    if (c != C) same_cams = false;
  }
  for (size_t si = 0; si < seqs.size(); ++si) {
    const Sequence& s = seqs[si];
    const size_t T = size_t(s.frames);
    kp.insert(kp.end(), s.keypoints3d.begin(), s.keypoints3d.end());
    kpr.insert(kpr.end(), s.keypoints3d_root.begin(), s.keypoints3d_root.end());
    kpn.insert(kpn.end(), s.keypoints3d_norm.begin(), s.keypoints3d_norm.end());
    if (s.has_labels) {
      tw.insert(tw.end(), s.twist.begin(), s.twist.end());
      mask.insert(mask.end(), s.twist_mask.begin(), s.twist_mask.end());
      fl.insert(fl.end(), s.flexion.begin(), s.flexion.end());
      at.insert(at.end(), s.arm_total_twist.begin(), s.arm_total_twist.end());
      r6.insert(r6.end(), s.segment_rot6d.begin(), s.segment_rot6d.end());
    } else {  // no labels: NaN, and the mask says missing
      tw.insert(tw.end(), T * 8, NAN);
      mask.insert(mask.end(), T * 8, kMaskMissing);
      fl.insert(fl.end(), T * 4, NAN);
      at.insert(at.end(), T * 2, NAN);
      r6.insert(r6.end(), T * 48, NAN);
    }
    if (same_cams && C > 0) {
      for (size_t t = 0; t < T; ++t)
        for (int c = 0; c < C; ++c) {
          k2.insert(k2.end(), s.cameras[c].keypoints2d.begin() + t * K * 2, s.cameras[c].keypoints2d.begin() + (t + 1) * K * 2);
          k3c.insert(k3c.end(), s.cameras[c].keypoints3d_cam.begin() + t * K * 3, s.cameras[c].keypoints3d_cam.begin() + (t + 1) * K * 3);
        }
      for (int c = 0; c < C; ++c) {
        const Camera& cam = s.cameras[c].camera;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) cR.push_back(float(cam.R(i, j)));
        for (int i = 0; i < 3; ++i) cT.push_back(float(cam.T[i]));
        cf.insert(cf.end(), {float(cam.f[0]), float(cam.f[1])});
        cc.insert(cc.end(), {float(cam.c[0]), float(cam.c[1])});
        ck.insert(ck.end(), {float(cam.k[0]), float(cam.k[1]), float(cam.k[2])});
        cp.insert(cp.end(), {float(cam.p[0]), float(cam.p[1])});
      }
    }
    const int32_t su = index_of(subjects, s.meta.subject), ac = index_of(actions, s.meta.action);
    for (size_t t = 0; t < T; ++t) {
      seq_i.push_back(int32_t(si));
      frame_i.push_back(int32_t(t));
      subj_i.push_back(su);
      act_i.push_back(ac);
    }
    frames += long(T);
  }
  const size_t N = seq_i.size(), S = seqs.size();
  NpzWriter w;
  w.add("keypoints3d", kp, {N, K, 3});
  w.add("keypoints3d_root", kpr, {N, K, 3});
  w.add("keypoints3d_norm", kpn, {N, K, 3});
  w.add("twist", tw, {N, 8});
  w.add("twist_mask", mask, {N, 8});
  w.add("flexion", fl, {N, 4});
  w.add("arm_total_twist", at, {N, 2});
  w.add("segment_rot6d", r6, {N, 8, 6});
  if (same_cams && C > 0) {
    const size_t c = size_t(C);
    w.add("keypoints2d", k2, {N, c, K, 2});
    w.add("keypoints3d_cam", k3c, {N, c, K, 3});
    w.add("cam_R", cR, {S, c, 3, 3});
    w.add("cam_T", cT, {S, c, 3});
    w.add("cam_f", cf, {S, c, 2});
    w.add("cam_c", cc, {S, c, 2});
    w.add("cam_k", ck, {S, c, 3});
    w.add("cam_p", cp, {S, c, 2});
  }
  w.add("sequence_index", seq_i, {N});
  w.add("frame_index", frame_i, {N});
  w.add("subject_index", subj_i, {N});
  w.add("action_index", act_i, {N});
  std::vector<float> fps;
  for (const auto& s : seqs) fps.push_back(float(s.fps));
  w.add("sequence_fps", fps, {S});
  w.add("keypoint_names", a.keypoint_names);
  w.add("limb_names", std::vector<std::string>(kLimbNames.begin(), kLimbNames.end()));
  w.add("sequence_names", names);
  w.add("subject_names", subjects);
  w.add("action_names", actions);
  w.write(out);
}

}  // namespace

std::string export_data(const std::string& input, const std::string& out, const ExportOptions& o) {
  if (o.format != "csv" && o.format != "npz" && o.format != "bvh") fail("export format must be bvh, csv or npz, got '" + o.format + "'");
  long frames = 0;
  if (is_hdf5(input)) {
    const auto names = select(input, o);
    if (o.format == "csv") {
      write_file_atomic(out, dataset_csv(input, names, frames));
    } else if (o.format == "npz") {
      dataset_npz(input, names, out, frames);
    } else {
      if (names.size() != 1) fail("--format bvh writes one sequence: choose it with --sequence NAME");
      const Sequence s = read_sequence(input, names[0], false, true);
      if (!s.has_motion) fail(input + ": sequence " + names[0] + " has no stored motion (marker source, or built with --no-motion)");
      SkeletalClip clip;
      clip.skeleton = s.skeleton;
      clip.motion = s.motion;
      write_bvh(out, bvh_from_clip(clip, o.rotation_order), o.metres_per_unit);
      frames = s.motion.frames;
    }
    return "wrote " + std::to_string(frames) + " frames of " + std::to_string(names.size()) + " sequences to " + out;
  }
  Recording r = load_recording(input, o.recording);
  if (o.format == "npz") fail(input + ": npz export needs a dataset (.h5); build one with stickbot data build");
  if (o.format == "bvh") {
    if (!r.skeletal) fail(input + ": BVH export needs a skeletal recording (.amc or .bvh), not " + r.format);
    SkeletalClip clip = r.clip;
    if (o.fps > 0) clip.motion = resample_motion(clip.motion, o.fps);
    write_bvh(out, bvh_from_clip(clip, o.rotation_order), o.metres_per_unit);
    frames = clip.motion.frames;
  } else {
    std::string s = "frame,time";
    if (r.skeletal) {
      SkeletalClip clip = r.clip;
      if (o.fps > 0) clip.motion = resample_motion(clip.motion, o.fps);
      const Poses p = forward_kinematics(clip.skeleton, clip.motion);
      for (const auto& j : clip.skeleton.joints) s += "," + j.name + "_x," + j.name + "_y," + j.name + "_z";
      s += '\n';
      for (int t = 0; t < p.frames; ++t) {
        s += std::to_string(t) + ",";
        num(s, t / clip.motion.fps);
        for (int j = 0; j < p.joints; ++j)
          for (int a = 0; a < 3; ++a) {
            s += ',';
            num(s, p.pos(t, j)[a]);
          }
        s += '\n';
      }
      frames = p.frames;
    } else {
      for (const auto& l : r.markers.labels) s += "," + l + "_x," + l + "_y," + l + "_z";
      s += '\n';
      for (int t = 0; t < r.markers.frames; ++t) {
        s += std::to_string(t) + ",";
        num(s, t / r.markers.rate);
        for (int m = 0; m < r.markers.markers(); ++m)
          for (int a = 0; a < 3; ++a) {
            s += ',';
            num(s, r.markers.at(t, m)[a]);
          }
        s += '\n';
      }
      frames = r.markers.frames;
    }
    write_file_atomic(out, s);
  }
  return "wrote " + std::to_string(frames) + " frames of " + input + " to " + out;
}

}  // namespace stickbot::data

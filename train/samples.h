// train/samples.h — training and evaluation samples from dataset sequences (data/dataset.h).
//
// A *stream* is the frames one model input sees in order: a sequence's 3D keypoints (rot), or
// one camera's 2D view of a sequence (rot2d, lift: one stream per camera). A *sample* is a
// frame of a stream; its input is the window of `window` frames ending `lag` frames after it
// (frames before the stream's start repeat the first frame, as nn::WindowedModel does at run
// time, and frames after its end the last), its target that frame's labels.
//
//   positions  P: dim x F, every stream's frames side by side (F = total frames); dim = K*3
//              (rot: STONES-normalised keypoints, metres) or K*2 (pixels)
//   targets    Y: out x F; rot/rot2d: 8 twist angles (radians) or 16 (sin, cos) values;
//              lift: (K-1)*3 root-relative camera-frame coordinates (metres), root excluded
//   weights    W: out x F, 0 where a label is masked (jump, missing, singular per config)
//   samples    the frames whose whole window and target are finite
// Features of a window (make_batch): per frame the positions, plus velocities and the limb-frame
// features (train/limb_features.h) when configured, after augmentation; then z-scored with the
// training set's statistics.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "data/camera.h"
#include "data/keypoint_set.h"
#include "nn/rng.h"
#include "nn/tensor.h"
#include "train/config.h"
#include "train/limb_features.h"

namespace stickbot::nn {
struct LoadedModelInfo;
}

namespace stickbot::train {

struct SeqInfo {
  std::string name, subject, action;
};

struct SampleSet {
  Task task = Task::Rot;
  int window = 1, lag = 0, dim = 0, out = 0;
  bool sincos = false, velocities = false, limb_frames = false, test_flip = false;
  LimbFeatureIndex limb_index;   // when limb_frames or the twist augmentation
  std::vector<TwistChain> twist_chains;  // when the twist augmentation
  nn::Mat<float> P, Y, W;
  nn::Mat<float> TW;  // 2 x F (mask.straight_total): 1 where only the arm total of that side is trained
  // Per frame: stream, sequence, frame in sequence; for evaluation: raw twist (8), flexion (4),
  // arm total twist (2), and the full root-relative 3D target in metres for lift.
  std::vector<int> frame_stream, frame_seq, frame_index;
  nn::Mat<float> twist, flexion, arm_total_twist;
  // Per stream: first global frame, camera principal point x (for 2D mirroring), camera name.
  std::vector<int64_t> stream_start;
  std::vector<double> stream_cx;
  std::vector<std::string> stream_camera;
  // Camera tasks with the view augmentation: each stream's camera and, per frame, the keypoints
  // in that camera's frame (3K x F, metres) to turn and project again.
  std::vector<data::Camera> stream_cam;
  nn::Mat<float> C3;
  // The bone augmentation's tree over the set's edges, from the origin outwards: bone_child[i]
  // hangs from bone_parent[i] (parents come first); bone_group[i] is shared by a left/right pair.
  std::vector<int> bone_child, bone_parent, bone_group;
  bool root_relative_2d = false;
  std::vector<SeqInfo> seqs;
  std::vector<int64_t> samples;  // global frame indices usable as samples
  long dropped_nonfinite = 0;    // frames dropped for NaN inputs or targets
  std::vector<std::string> keypoint_names, limb_names;
  data::KeypointSet set;
  int root = -1;                 // keypoint excluded from lift targets (-1: none)

  int64_t frames() const { return P.cols(); }
  // Global frame of window position j (0 = oldest) for the sample at global frame g, clamped
  // to g's stream.
  int64_t window_frame(int64_t g, int j) const {
    const int si = frame_stream[size_t(g)];
    const int64_t start = stream_start[size_t(si)];
    const int64_t end = size_t(si) + 1 < stream_start.size() ? stream_start[size_t(si) + 1] - 1 : frames() - 1;
    return std::min(end, std::max(start, g - (window - 1) + lag + j));
  }
  int features_per_frame() const { return int(train::features_per_frame(dim, velocities, limb_frames)); }
};

struct SampleFilter {
  std::vector<std::string> subjects;  // empty = all
};

// Reads every sequence of the given subjects from the datasets. Errors: unknown subjects (the
// message lists the available ones), a dataset without the labels or cameras the task needs,
// different keypoint sets across files, no samples left.
SampleSet load_samples(const std::vector<std::string>& datasets, const std::vector<std::string>& subjects,
                       const RunConfig& cfg);

// Subjects present in the datasets.
std::vector<std::string> dataset_subjects(const std::vector<std::string>& datasets);

// Per-feature z-score statistics of a set's window features (over its samples).
struct Normaliser {
  nn::Vec<float> in_mean, in_std, out_mean, out_std;  // out_* empty = outputs not normalised
  nn::Vec<float> in_keep;  // 0 for features that never vary in training (zeroed), else 1
  static Normaliser fit(const SampleSet& s, bool outputs);
  // The statistics a training run stores in its model file (arrays input_mean, input_std,
  // input_keep, output_mean, output_std; train/run.cpp). Throws naming `path` when absent.
  static Normaliser from_model(const nn::LoadedModelInfo& info, const std::string& path);
  void apply_inputs(nn::Mat<float>& x) const;
  void apply_outputs(nn::Mat<float>& y) const;
  void invert_outputs(nn::Mat<float>& y) const;
};

struct Augment {
  bool mirror = false;
  double mirror_p = 0.5;  // chance of mirroring a sample when `mirror` (1: every sample, as flip-averaged prediction uses)
  double scale_min = 1, scale_max = 1, noise = 0, yaw_rad = 0, twist_rad = 0, twist_p = 0.5, view_rad = 0,
         bone_scale = 0;
  bool any() const {
    return mirror || scale_min != 1 || scale_max != 1 || noise > 0 || yaw_rad > 0 || twist_rad > 0 || view_rad > 0 ||
           bone_scale > 0;
  }
};
Augment augment_from(const RunConfig& c);

// Gathers samples idx[0..n) into x (features x n*window, normalised), y (out x n) and w
// (out x n). `aug` and `rng` may be null (evaluation). Buffers are resized only when n changes.
// `totals` (optional, 4 x n): the samples' arm total twists (left, right; radians, augmented
// like the targets) and their straight-elbow weights (s.TW).
void make_batch(const SampleSet& s, const Normaliser& norm, const int64_t* idx, int64_t n, const Augment* aug,
                nn::Rng* rng, nn::Mat<float>& x, nn::Mat<float>& y, nn::Mat<float>& w,
                nn::Mat<float>* totals = nullptr);

// mask.straight_total: where a side's arm labels are masked as straight but its total is known,
// sets the upper-arm target to total - predicted forearm and the forearm's to total - predicted
// upper arm (weight = the total's). With the targets held fixed this is the gradient of the
// squared error of (upper + forearm - total): the network keeps its own split and learns the sum.
// pred: raw network outputs (out x n) of the batch; y, w as make_batch gave them.
void supervise_straight_totals(const SampleSet& s, const nn::Mat<float>& pred, const nn::Mat<float>& totals,
                               nn::Mat<float>& y, nn::Mat<float>& w);

// Left <-> right on one sample's targets in place (y: s.out values, raw or normalised with
// mirror-symmetric statistics; w: the same count, or null). Mirroring twice gives the input back.
void mirror_targets(const SampleSet& s, float* y, float* w);

// Decodes network outputs (after invert_outputs) into angles (8 x n) for rot tasks.
nn::Mat<float> decode_angles(const SampleSet& s, const nn::Mat<float>& out);

}  // namespace stickbot::train

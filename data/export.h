// data/export.h — `stickbot data export`: what the toolkit computed, in formats others read.
//
// Contract
//   From a dataset (selection by subjects and/or sequence names; empty = all):
//     csv: one row per frame: sequence, subject, action, frame, time, then <kp>_x/_y/_z (world,
//          metres) for every keypoint, twist_<limb>, mask_<limb>, flexion_*, arm_total_twist_*.
//     npz: the arrays of the split concatenated over frames: keypoints3d, keypoints3d_root,
//          keypoints3d_norm (N, K, 3), twist, twist_mask (N, 8), flexion (N, 4),
//          arm_total_twist (N, 2), segment_rot6d (N, 8, 6), keypoints2d (N, C, K, 2) and
//          keypoints3d_cam (N, C, K, 3) when every sequence has the same C cameras, per-frame
//          sequence_index / frame_index / subject_index / action_index (N,), and per-sequence
//          camera parameters cam_R (S, C, 3, 3), cam_T, cam_f, cam_c, cam_k, cam_p; names in
//          keypoint_names, limb_names, sequence_names, subject_names, action_names.
//     bvh: one sequence (`sequence`) with its stored motion, lengths in metres_per_unit.
//   From a skeletal recording: bvh (the motion as read, optionally resampled to fps) or csv of
//   every joint's world position; from a marker recording: csv of the markers.
//   Everything is written atomically. Unknown subjects/sequences or an empty split fail.
#pragma once

#include <string>
#include <vector>

#include "data/recording.h"

namespace stickbot::data {

struct ExportOptions {
  std::string format;  // csv, npz, bvh
  std::vector<std::string> subjects, sequences;
  double metres_per_unit = 1;  // BVH length unit
  double fps = 0;              // recordings: resample first (0 = keep)
  std::string rotation_order = "ZXY";
  RecordingOptions recording;
};

// Returns a one-line summary ("wrote N frames of S sequences to X").
std::string export_data(const std::string& input, const std::string& out, const ExportOptions& options);

}  // namespace stickbot::data

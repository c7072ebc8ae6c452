// train/evaluate.h — `stickbot eval`: a trained model on held-out subjects.
//
// Contract
//   evaluate() loads the model (everything it needs is in the file: task, keypoint set, window,
//   statistics, OLS coefficients of the training split), builds samples of `subjects` from the
//   datasets as the model was trained, predicts, and computes the metrics (train/metrics.h) of
//   the model and of two baselines fitted on the training split: OLS linear regression and the
//   training mean. Writes out/metrics.json and a self-contained out/report.html (inline SVG, no
//   network access needed), atomically. Returns the metrics object:
//     always: task, subjects, frames, model, baselines {ols, mean}, per_action
//     rot:  rmse_deg_mean, r2_mean, mplae_deg, mse_deg2_mean, mse_ratio_vs_ols (OLS MSE / model
//           MSE), per_limb (name -> {rmse_deg, r2, mse, ...}), strata (elbow flexion bin ->
//           arm limb -> rmse_deg), arm_total_twist_rmse_deg {left, right}, constant_limbs
//     lift: mpjpe_mm, pa_mpjpe_mm (Protocol #1 / #2, mean over frames), n_mpjpe_mm (scale
//           aligned), mpjpe_mm_by_action_mean, mpjpe_ratio_vs_ols, per_joint (name -> mm)
//   predictions (optional, .npz, atomic): every sample's prediction and truth for users' own
//   analysis: pred, truth (N x K x 3 root-relative camera-frame metres, root row 0, for lift;
//   N x 8 radians in limb order for rot, with weights N x 8: 0 = masked label), sequence and
//   frame (N, int32: index into sequence_names / frame within that sequence), camera (N, int32
//   index into camera_names; -1 for rot), sequence_names, sequence_subjects, sequence_actions,
//   camera_names, and keypoint_names (lift) or limb_names (rot).
//   Means skip constant targets (reported in constant_limbs).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace stickbot::train {

struct EvalOptions {
  std::string model;
  std::vector<std::string> data;
  std::vector<std::string> subjects;
  std::string out;  // empty: no files
  std::string predictions;  // .npz of every sample's prediction and truth (empty: none)
  bool quiet = false;
};

nlohmann::json evaluate(const EvalOptions& opt);

}  // namespace stickbot::train

// train/metrics.h — how good a prediction is, the way the papers measure it.
//
// Angles (radians in, degrees out); every difference is wrapped to (-180, 180] deg first.
//   per limb: mse_deg2, rmse_deg, mae_deg, r2 = 1 - SS_res / SS_tot (SS_tot around the circular
//   mean of the truth), rom_true_deg / rom_pred_deg (range of motion as STONES Table 1: max - min
//   of the values unwrapped around the truth's circular mean), frames. A limb whose truth varies
//   by less than 0.5 deg (std) is `constant` (the HDM05 knee is a hinge: shank twist is 0) and
//   gets r2 = NaN (JSON null) instead of a meaningless value; means skip constant limbs.
//   mplae_deg: STONES' mean per-limb angle error, the mean |error| over frames and non-constant
//   limbs. Weights (8 x N, 0/1) exclude masked labels.
// Positions (lift): MPJPE = mean Euclidean distance per joint (Protocol #1); PA-MPJPE = the
//   same after aligning each predicted pose to the truth by a similarity transform (rotation,
//   translation, scale: Procrustes, Protocol #2). Input rows are J x 3 joints (metres), output mm.
// OLS baseline: closed-form least squares with a bias column (ridge 1e-6 for stability).
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "nn/tensor.h"

namespace stickbot::train {

struct LimbMetrics {
  double mse_deg2 = 0, rmse_deg = 0, mae_deg = 0, r2 = 0, rom_true_deg = 0, rom_pred_deg = 0;
  long frames = 0;
  bool constant = false;
};

struct AngleMetrics {
  std::vector<LimbMetrics> limbs;
  double rmse_deg_mean = 0, r2_mean = 0, mse_deg2_mean = 0, mplae_deg = 0;
  long frames = 0;
};

// pred, truth, weights: L x N (weights may be empty = all 1).
AngleMetrics angle_metrics(const nn::Mat<float>& pred, const nn::Mat<float>& truth, const nn::Mat<float>& weights);
nlohmann::json to_json(const AngleMetrics& m, const std::vector<std::string>& limb_names);

// Wrapped difference in degrees.
double angle_diff_deg(double pred, double truth);

// Rows: J x 3 coordinates per column (metres). Returns the mean error in millimetres; per_joint
// (J) filled when given.
double mpjpe_mm(const nn::Mat<float>& pred, const nn::Mat<float>& truth, std::vector<double>* per_joint = nullptr);
double pa_mpjpe_mm(const nn::Mat<float>& pred, const nn::Mat<float>& truth, std::vector<double>* per_joint = nullptr);
// N-MPJPE (VideoPose3D): each predicted frame scaled by the s minimising ||s p - t|| over its
// joints (s = <p, t> / <p, p>), then MPJPE. Root-relative poses: it shows the part of the error
// that is body size and distance from the camera, which a single 2D view cannot tell apart.
double n_mpjpe_mm(const nn::Mat<float>& pred, const nn::Mat<float>& truth, std::vector<double>* per_joint = nullptr);
// The similarity transform (s, R, t) minimising ||s R a + t - b|| over the joints (columns of
// 3 x J matrices), applied to a. Umeyama's method with reflection guarded.
Eigen::Matrix3Xd procrustes_align(const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b);

// Linear least squares y ~ W [x; 1] fitted on (features x N, outputs x N); predict() applies it.
struct OlsModel {
  nn::Mat<double> W;  // outputs x (features + 1)
  static OlsModel fit(const nn::Mat<float>& x, const nn::Mat<float>& y, const nn::Mat<float>& w);
  nn::Mat<float> predict(const nn::Mat<float>& x) const;
};

}  // namespace stickbot::train

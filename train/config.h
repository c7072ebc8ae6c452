// train/config.h — a training recipe (configs/*.json): task, inputs, targets, augmentation,
// network, loss, optimizer, schedule, batch, epochs, early stopping.
//
// JSON keys (all optional except task and network):
//   "task": "rot" | "rot2d" | "lift"
//       rot   window of 3D stick-figure keypoints (STONES-normalised) -> 8 limb twist angles
//       rot2d window of 2D keypoints from one camera -> 8 limb twist angles
//       lift  window of 2D keypoints from one camera -> 3D keypoints relative to the root joint
//             in that camera's frame (metres), root excluded (Martinez et al. 2017)
//   "window": frames per sample (the target is the last frame's); 1 = single frame
//   "lag": 0 (frames of look-ahead: the target is the frame `lag` before the window's last, so
//          0 <= lag < window; a window of 2L+1 with lag L is centred. A lagged model answers
//          `lag` frames late, so only offline use (eval) takes it; the real-time runtime refuses it)
//   "test_flip": false (lift: predict also from the left-right mirrored 2D input, about the
//          camera's principal point, mirror that prediction back and average the two; eval, the
//          validation metric and the runtime all do it, at twice the network work. Pairs with
//          augment.mirror, though a model trained without it gains too)
//   "angles": "wrapped" (predict radians, angular MSE on wrapped differences) | "sincos"
//             (predict sin and cos of each angle, MSE; decoded with atan2)
//   "inputs": {"velocities": false (append x_t - x_{t-1}), "root_relative_2d": false (2D
//             inputs minus the root keypoint; Martinez uses raw pixels), "scale": "none" |
//             "torso" (3D inputs divided by the sequence's median torso length),
//             "limb_frames": false (rot: append train/limb_features.h's 52 limb-frame
//             directions and twist angles per frame; needs stick24 / Kinect v2 names)}
//   "mask":   {"jumps": true (ignore label frames next to a discontinuity), "singular": false
//             (ignore arm labels where the elbow is nearly straight), "missing": true,
//             "straight_total": false (with "singular": there, train the arm total twist
//             instead: upper arm + forearm against the label's sum, which stays well defined;
//             train/samples.h supervise_straight_totals)}
//   "augment": {"mirror": false (swap left/right; twists change sign), "scale": [1, 1]
//             (random size factor), "noise": 0 (Gaussian, metres for 3D / pixels for 2D),
//             "yaw_deg": 0 (random rotation about the vertical axis, 3D inputs),
//             "twist_deg": 0 (rot: with probability "twist_p" (0.5) per sample, turn each upper
//             arm, forearm and thigh about its long axis by a uniform angle in +-twist_deg and
//             add it to the label, train/limb_features.h TwistChain),
//             "view_deg": 0 (rot2d, lift: turn the person about the camera's vertical axis
//             through the pelvis by a uniform angle in +-view_deg and project again with the
//             camera's intrinsics: a new viewpoint per sample; lift targets turn alike),
//             "bone_scale": 0 (rot2d, lift: scale each bone of the camera-frame skeleton by a
//             uniform factor in 1 +- bone_scale, the same for a left/right pair, and project
//             again: new body proportions per sample; lift targets follow the new skeleton)}
//   "network": an nn/builder.h architecture; the outermost "in" and the last layer's
//             "out": "auto" are filled in from the data. Or {"martinez": {"width": 1024,
//             "blocks": 2, "dropout": 0.5, "max_norm": 1, "batchnorm": true}}.
//   "loss": "mse" | "l1" | "angular_mse" | "mpjpe" (default: angular_mse for wrapped angles,
//           mse otherwise)
//   "optimizer": nn/optim.h JSON; "schedule": nn/schedule.h JSON; "clip_grad_norm": 0
//   "ema": 0 (off) or a decay in (0, 1): a moving average of the weights (nn/weight_average.h)
//          is what gets validated and saved as model.h5; last.h5 keeps the live weights too
//   "batch": 256, "epochs": 200, "early_stopping": {"patience": 10, "min_delta": 0}
//   "normalise_outputs": true for lift (z-score targets from training statistics)
//   "description": free text
// Unknown keys are errors: a typo must not silently change a recipe.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "nn/optim.h"
#include "nn/schedule.h"

namespace stickbot::train {

enum class Task { Rot, Rot2d, Lift };

struct RunConfig {
  Task task = Task::Rot;
  int window = 1, lag = 0;
  bool sincos = false, test_flip = false;
  bool velocities = false, root_relative_2d = false, limb_frames = false;
  std::string scale = "none";
  bool mask_jumps = true, mask_singular = false, mask_missing = true, straight_total = false;
  bool mirror = false;
  double scale_min = 1, scale_max = 1, noise = 0, yaw_deg = 0, twist_deg = 0, twist_p = 0.5, view_deg = 0, bone_scale = 0;
  nlohmann::json network;
  std::string loss;
  nn::OptimConfig optim;
  nlohmann::json schedule = nlohmann::json::object();
  double clip_grad_norm = 0;
  double ema = 0;  // weight average decay (nn/weight_average.h); 0 = off
  int batch = 256, epochs = 200, patience = 10;
  double min_delta = 0;
  bool normalise_outputs = false;
  std::string description;
  nlohmann::json source;  // the JSON as given
};

// Throws std::invalid_argument naming `origin` (a file name) and the bad key or value.
RunConfig parse_run_config(const nlohmann::json& j, const std::string& origin);
RunConfig load_run_config(const std::string& path);  // a path, or a name in configs/
nlohmann::json to_json(const RunConfig& c);

std::string task_name(Task t);
// Network inputs per frame for `dim` position values (K*3 or K*2): the positions, their
// velocities when configured, the limb-frame features when configured.
long features_per_frame(long dim, bool velocities, bool limb_frames);
long features_per_frame(const RunConfig& c, long dim);
bool task_uses_cameras(Task t);

// The network architecture for `in` features per frame and `out` outputs.
nlohmann::json resolve_network(const RunConfig& c, long in, long out);

}  // namespace stickbot::train

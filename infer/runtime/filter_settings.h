// infer/runtime/filter_settings.h — how the runtime smooths keypoints and twists
// (infer/runtime/keypoint_tracker.h). Units: metres and seconds for keypoints, radians for twists.
#pragma once

#include <string>

namespace stickbot::infer {

enum class FilterKind { None, Kalman, OneEuro };
FilterKind parse_filter_kind(const std::string& s);  // "none" | "kalman" | "one-euro"; std::invalid_argument
const char* filter_kind_name(FilterKind k);

struct FilterSettings {
  FilterKind kind = FilterKind::Kalman;
  // Constant-velocity Kalman (the G1 teleoperation report's per-joint 3D filter): white-noise
  // acceleration of this standard deviation drives the motion model; measurements have this
  // standard deviation.
  double kalman_acceleration = 30;   // m/s^2 (rad/s^2 for twists)
  double kalman_measurement = 0.02;  // m (rad for twists: x 5)
  // One-Euro (Casiez et al. 2012): cutoff = min_cutoff + beta * |speed|.
  double one_euro_min_cutoff = 1.5;  // Hz
  double one_euro_beta = 0.5;        // Hz per m/s
  double one_euro_d_cutoff = 1.0;    // Hz, for the speed estimate
  // Outlier gate: a measurement farther from the estimate than gate_speed x elapsed time is
  // treated as missing (a pose estimator's limb swap), until the keypoint counts as lost. 0 = off.
  // Not applied with kind None (filters off: every finite measurement is taken).
  double gate_speed = 15;  // m/s
};

}  // namespace stickbot::infer

// infer/render/limit_proximity.h — how close a joint is to its position limits, and the colour
// the renderer gives that closeness.
//
// Contract
//   limit_proximity(joint, value): 0 at the middle of [lower, upper], 1 at (or beyond) a limit,
//   linear in between: 1 - (distance to the nearer limit) / (half the range). Unbounded
//   (continuous) joints and zero-width ranges give 0 (nothing to be near).
//   proximity_colour(p): BGR (OpenCV order), p clamped to [0, 1]; hue runs green (p = 0) ->
//   yellow (0.5) -> red (1) at full saturation: exactly (0, 255, 0) at 0 and (0, 0, 255) at 1.
#pragma once

#include <opencv2/core.hpp>

#include "infer/robot/robot_model.h"

namespace stickbot::infer::render {

double limit_proximity(const Joint& joint, double value);
cv::Scalar proximity_colour(double proximity);

}  // namespace stickbot::infer::render

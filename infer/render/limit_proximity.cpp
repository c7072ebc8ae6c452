#include "infer/render/limit_proximity.h"

#include <algorithm>
#include <cmath>

namespace stickbot::infer::render {

double limit_proximity(const Joint& joint, double value) {
  const double half = 0.5 * (joint.upper - joint.lower);
  if (!joint.bounded || !(half > 0) || !std::isfinite(value)) return 0;
  const double to_nearer = std::min(value - joint.lower, joint.upper - value);
  return std::clamp(1.0 - to_nearer / half, 0.0, 1.0);
}

cv::Scalar proximity_colour(double p) {
  p = std::clamp(std::isfinite(p) ? p : 0.0, 0.0, 1.0);
  // Green -> yellow keeps red rising with green full; yellow -> red drops green: a hue sweep
  // from 120 to 0 degrees without the dull olive a straight RGB blend gives at the midpoint.
  const double red = p < 0.5 ? 2 * p : 1.0, green = p < 0.5 ? 1.0 : 2 * (1 - p);
  return cv::Scalar(0, std::round(255 * green), std::round(255 * red));
}

}  // namespace stickbot::infer::render

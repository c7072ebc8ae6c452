#include "data/augment.h"

#include <cmath>

namespace stickbot::data {

void add_pixel_noise(Eigen::Vector2d* pts, size_t n, double sigma, std::mt19937_64& rng) {
  if (!(sigma > 0)) return;
  std::normal_distribution<double> N(0.0, sigma);
  for (size_t i = 0; i < n; ++i)
    if (pts[i].allFinite()) pts[i] += Eigen::Vector2d(N(rng), N(rng));
}

void drop_keypoints(Eigen::Vector2d* pts, size_t n, double p, std::mt19937_64& rng) {
  if (!(p > 0)) return;
  std::uniform_real_distribution<double> U(0, 1);
  for (size_t i = 0; i < n; ++i)
    if (pts[i].allFinite() && U(rng) < p) pts[i].setConstant(NAN);
}

}  // namespace stickbot::data

// data/augment.h — 2D keypoint augmentation: Gaussian pixel noise and random dropout.
//
// Contract
//   add_pixel_noise: adds N(0, sigma_px^2) to both coordinates of every finite point.
//   drop_keypoints: sets each finite point to NaN with probability p (a detector's missed joint).
//   Both are deterministic for a given std::mt19937_64 state and do not allocate.
#pragma once

#include <Eigen/Core>
#include <random>

namespace stickbot::data {

void add_pixel_noise(Eigen::Vector2d* pts, size_t n, double sigma_px, std::mt19937_64& rng);
void drop_keypoints(Eigen::Vector2d* pts, size_t n, double p, std::mt19937_64& rng);

}  // namespace stickbot::data

// data/gap_fill.h — cubic interpolation across short gaps in point trajectories.
//
// Contract
//   points[t * K + k] (metres), NaN = missing. A run of missing frames of length <= max_gap with
//   valid samples on both sides is filled per coordinate by a cubic Hermite curve through the two
//   bracketing samples, with slopes from their outer neighbours (one-sided when those are missing).
//   Longer gaps, and gaps touching the first or last frame, stay NaN and are reported.
//   flags[t * K + k] (optional, same size) gets kFilled / kMissing.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace stickbot::data {

constexpr uint8_t kFilled = 1;
constexpr uint8_t kMissing = 2;

struct GapReport {
  int filled_gaps = 0, filled_samples = 0;      // per keypoint runs
  int long_gaps = 0, long_samples = 0;          // left missing: longer than max_gap
  int edge_gaps = 0, edge_samples = 0;          // left missing: at the start or the end
  int longest_gap = 0;
};

GapReport fill_gaps(std::vector<Eigen::Vector3d>& points, int frames, int K, int max_gap, std::vector<uint8_t>* flags = nullptr);

}  // namespace stickbot::data

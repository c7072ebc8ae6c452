// infer/runtime/model_files.h — model files in the layout `stickbot train` writes (model.h5:
// network, task/config/keypoint-set metadata, z-score statistics; docs/formats-model.md), with
// untrained, seeded random weights. For benchmarks and tests of the runtime: the cost of a
// frame does not depend on the weights, only on the architecture (configs/<name>.json).
//
//   input statistics: mean 0, std `input_std` (pixels for lift / rot2d, STONES-normalised metres
//     for rot);
//   lift outputs: mean `output_mean` ((K-1) x 3 root-relative camera-frame metres, zeros when
//     empty) and std `output_std` — a small std around a plausible pose gives lifted poses that
//     vary from frame to frame the way real ones do, so the IK downstream has real work.
// Throws std::invalid_argument for unknown configs or keypoint sets.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace stickbot::infer {

struct UntrainedModelSpec {
  std::string config = "stones";        // a name in configs/ or a path
  std::string keypoint_set = "stick24";
  uint64_t seed = 1;
  double input_std = 1.0;
  std::vector<double> output_mean;      // lift only
  double output_std = 1.0;              // lift only
  double mirror_cx = 0;                 // lift: the principal point x a test_flip model mirrors about (pixels)
};

// Writes the file; returns its number of network parameters.
long write_untrained_model(const std::string& path, const UntrainedModelSpec& spec);

}  // namespace stickbot::infer

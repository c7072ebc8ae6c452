// infer/render/render_inputs.h — what `stickbot render` (and the demo) can draw, from files.
//
// Contract
//   classify_input(path): Human for .bvh, .amc, a stickbot dataset .h5 and keypoint .json
//   (infer/retarget/human_motion_io.h: "positions"); Trajectory for .csv, a trajectory .h5
//   (joint_pos) and trajectory .json (joint_pos). Anything else: std::invalid_argument.
//   load_human_frames(path, options):
//     .bvh / .amc   data::load_recording (AMC: options.asf, else found beside it; frame rate
//                   from options.amc_fps, else the name's _<fps> suffix, else 120), keypoints of
//                   options.keypoints through options.map ("auto": acclaim for AMC; for BVH the
//                   first of acclaim, bandai that fits the skeleton).
//     .h5           options.sequence of a dataset (data::read_sequence), its own keypoint set;
//                   a missing sequence fails listing the ones there are.
//     .json         keypoint JSON; edges from the canonical names.
//   The label is the clip's name (file stem, or the sequence name).
//   Errors: std::invalid_argument / data::DataError naming the file.
#pragma once

#include <string>

#include "infer/render/human_frames.h"

namespace stickbot::infer::render {

enum class InputKind { Human, Trajectory };
InputKind classify_input(const std::string& path);

struct HumanInputOptions {
  std::string asf, sequence;
  std::string keypoints = "stick24", map = "auto";
  double amc_fps = 0;
};

HumanFrames load_human_frames(const std::string& path, const HumanInputOptions& options);

}  // namespace stickbot::infer::render

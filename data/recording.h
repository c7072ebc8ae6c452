// data/recording.h — open any supported recording by its extension.
//
// Contract
//   .amc (+ ASF), .bvh -> skeletal (SkeletalClip); .c3d, .trc, .csv (Motive) -> markers.
//   AMC skeleton: options.asf, else the only .asf in the AMC's folder or in a sibling asf/
//   folder whose name (without .asf) is a prefix of the AMC's name (HDM_tr.asf for
//   HDM_tr_squat1Reps_001_120.amc; the longest such prefix wins).
//   AMC frame rate: options.source_fps, else a "_<fps>" suffix of the file name (HDM05's
//   "..._120.amc"), else 120 (CMU's rate) with a warning.
//   Lengths: options.metres_per_unit overrides the unit of BVH (else guessed, with a warning) and
//   ASF (else its :units). up_axis overrides the format's default vertical axis.
//   Failures are DataErrors naming the file.
#pragma once

#include <string>
#include <vector>

#include "data/markers.h"
#include "data/skeleton.h"

namespace stickbot::data {

struct RecordingOptions {
  std::string asf;
  double source_fps = 0;
  double metres_per_unit = 0;
  std::string up_axis;
  bool allow_truncated_c3d = false;
};

struct Recording {
  std::string path, format;  // format: amc, bvh, c3d, trc, csv
  bool skeletal = false;
  SkeletalClip clip;         // skeletal
  MarkerTable markers;       // marker formats
  double fps = 0;
  double metres_per_unit = 1;  // the file's length unit (for camera files in that unit)
  std::string up_axis = "y";
  std::vector<std::string> warnings;
  int frames() const { return skeletal ? clip.motion.frames : markers.frames; }
};

Recording load_recording(const std::string& path, const RecordingOptions& options = {});

std::string recording_format(const std::string& path);  // "" when unsupported
std::string find_asf_for_amc(const std::string& amc_path);
// fps from a "_<number>" suffix of the stem, 0 when there is none.
double fps_from_name(const std::string& path);

}  // namespace stickbot::data

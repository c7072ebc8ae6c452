// data/build.h — `stickbot data build`: recordings -> one HDF5 dataset.
//
// Contract
//   inputs: files or folders (searched recursively for .amc .bvh .c3d .trc .csv; .csv files are
//   read as Motive exports). Files are processed in parallel (OpenMP), written in input order.
//   Subjects and actions: a manifest CSV (columns file + subject|actor + action|motion_class), else
//   the regexes' first capture group applied to the file name (without folder and extension),
//   else the defaults: HDM05 "HDM_<subject>_<action>_<take>_<fps>" and CMU "<subject>_<trial>".
//   Sequence names are the file stems (made unique with "_2", "_3"...).
//   Any bad input fails the whole build with a DataError naming the file; the output is written
//   to a temp file and only renamed into place after the last sequence, so a failed build
//   leaves no file behind. Warnings go to `warn` (stderr in the CLI).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "data/recording.h"
#include "data/sequence.h"

namespace stickbot::data {

struct BuildOptions {
  SequenceOptions sequence;
  RecordingOptions recording;
  std::string subject_regex, action_regex, manifest;
  bool progress = true;
  int threads = 0;  // 0 = OpenMP default
};

struct BuildReport {
  int sequences = 0;
  long frames = 0;
  double seconds = 0;
  std::vector<std::string> warnings;
};

std::vector<std::string> expand_inputs(const std::vector<std::string>& inputs);
// subject, action of a file (first capture groups; defaults for HDM05 and CMU names).
std::pair<std::string, std::string> subject_action(const std::string& path, const std::string& subject_regex,
                                                   const std::string& action_regex);

// The skeleton map that fits the inputs: "acclaim" for AMC, "bandai" for BVH, "none" for marker
// tables; throws std::invalid_argument when the inputs mix kinds.
std::string default_map_name(const std::vector<std::string>& files);

BuildReport build_dataset(const std::vector<std::string>& inputs, const std::string& out, const BuildOptions& options,
                          const std::function<void(const std::string&)>& warn = {});

}  // namespace stickbot::data

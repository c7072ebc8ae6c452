// data/info.h — `stickbot data info`: what a dataset or a single recording contains.
//
// Contract
//   dataset_info(path) -> JSON object with at least: "sequences", "frames", "fps" (one number
//   when all sequences share it, else a list), "subjects" and "actions" (name -> {"sequences",
//   "frames"}), "keypoint_set", "keypoints", "labels" (limb -> {mean, std, min, max (radians),
//   constant, frames, masked: {jump, repaired, missing, singular}}), "flexion" and
//   "arm_total_twist" statistics, and "discontinuities" (sequence -> limb -> {jumps, repaired,
//   masked_frames}) for every sequence with at least one jump.
//   recording_info(path, options) -> for C3D: points, labels, frames, frames_in_file, rate,
//   analogs, analog_labels, analog_rate, processor, storage; for skeletal formats: joints,
//   joint_names, frames, fps, units; for TRC/CSV: markers, labels, frames, rate, missing.
//   format_info_text renders either as a short human-readable report.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "data/recording.h"

namespace stickbot::data {

nlohmann::json dataset_info(const std::string& path);
nlohmann::json recording_info(const std::string& path, const RecordingOptions& options);
std::string format_info_text(const nlohmann::json& info);

}  // namespace stickbot::data

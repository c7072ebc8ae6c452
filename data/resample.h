// data/resample.h — resampling frame sequences to a target frame rate.
//
// Contract
//   Output frame i is at time i / fps_out, for every i with i / fps_out <= (frames - 1) / fps_in.
//   resampled_frames gives that count. Where the ratio is an integer the output frames are
//   exactly the input frames i * ratio (no interpolation error).
//   resample_points: Catmull-Rom cubic per coordinate (linear next to a missing neighbour; NaN
//     where a bracketing sample is missing). resample_angles: wrap-aware linear interpolation of
//     series in radians (the shorter way round), result wrapped to (-pi, pi]. resample_linear:
//     plain linear. resample_rotations: quaternion slerp. resample_mask: OR of the bracketing
//     frames' bits.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace stickbot::data {

int resampled_frames(int frames, double fps_in, double fps_out);
// Source position of output frame i (in input frames).
double source_position(int i, double fps_in, double fps_out);

void resample_points(const std::vector<Eigen::Vector3d>& in, int frames, int K, double fps_in, double fps_out,
                     std::vector<Eigen::Vector3d>& out);
void resample_linear(const std::vector<double>& in, int frames, int channels, double fps_in, double fps_out, std::vector<double>& out);
void resample_angles(const std::vector<double>& in, int frames, int channels, double fps_in, double fps_out, std::vector<double>& out);
void resample_rotations(const std::vector<Eigen::Quaterniond>& in, int frames, int channels, double fps_in, double fps_out,
                        std::vector<Eigen::Quaterniond>& out);
void resample_mask(const std::vector<uint8_t>& in, int frames, int channels, double fps_in, double fps_out, std::vector<uint8_t>& out);

}  // namespace stickbot::data

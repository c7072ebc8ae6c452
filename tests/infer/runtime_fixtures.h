// tests/infer/runtime_fixtures.h — what the real-time runtime tests share: a small humanoid
// (15 joints, floating base) and its map, for tests that need many frames fast; a synthetic
// stick24 person (z up, metres) that stands, swings its arms and squats; model files with
// random weights written the way `stickbot train` writes them.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "infer/retarget/retarget_map.h"
#include "infer/robot/robot_model.h"
#include "infer/runtime/input_frame.h"
#include "tests/common/temp_dir.h"

namespace stickbot::test {

infer::RobotModel toy_humanoid();
infer::RetargetMap toy_humanoid_map(const infer::RobotModel& model);  // bound

// stick24 keypoints of frame t (fps 30): standing still for the first `still` frames, then
// swinging both arms and bobbing down.
std::vector<Eigen::Vector3d> stick24_pose(int t, int still = 5);
// The pose as a parsed 3D frame of the stream.
infer::InputFrame stick24_frame(int t, int still = 5);
void set_frame(const std::vector<Eigen::Vector3d>& pose, double t, infer::InputFrame& f);

// A JSON Lines stream of `frames` stick24 frames (docs/formats-stream.md).
std::string stick24_jsonl(int frames);

// Model files like stickbot train's, random weights; `net` is an nn/builder.h architecture for
// `inputs` features and `outputs` raw outputs; `config` keys are added to the stored config
// (lift: {"test_flip": true} also stores the mirror axis, 640 px). Returns the path.
std::string write_model(const TempDir& dir, const std::string& name, const std::string& task, const std::string& keypoint_set,
                        int window, const std::string& architecture_json, int inputs, int outputs, uint64_t seed = 1,
                        double output_std = 1.0, const nlohmann::json& config = nlohmann::json::object());

}  // namespace stickbot::test

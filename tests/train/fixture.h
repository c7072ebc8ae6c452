// tests/train/fixture.h — a small generated dataset (data/motion_generator.h) for training tests:
// 3 subjects x 7 exercises x 1 take x 2 reps, stick24 keypoints, 2 virtual cameras, 30 fps.
#pragma once

#include <string>

#include "tests/common/temp_dir.h"

namespace stickbot::test {

// Writes the dataset once per process into a temp folder and returns its path.
const std::string& generated_dataset();
// A config file written into `dir` from JSON text; returns its path.
std::string write_config(const TempDir& dir, const std::string& name, const std::string& json_text);

}  // namespace stickbot::test

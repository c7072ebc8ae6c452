// tests/data/test_util.h — temp folders and corrupt-file generators for the data tests.
#pragma once

#include <filesystem>
#include <string>

#include "tests/common/temp_dir.h"

namespace stickbot::test {


void write_text(const std::string& path, const std::string& bytes);
std::string read_text(const std::string& path);
// Deterministic pseudo-random bytes.
std::string random_bytes(size_t n, unsigned seed);

}  // namespace stickbot::test

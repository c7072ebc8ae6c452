#include "tests/common/temp_dir.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>

namespace stickbot::test {

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  namespace fs = std::filesystem;
  path_ = (fs::temp_directory_path() / ("stickbot_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++))).string();
  fs::remove_all(path_);
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

const std::string& scratch_dir() {
  static const TempDir d;
  return d.path();
}

}  // namespace stickbot::test

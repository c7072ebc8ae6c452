#include "tests/common/paths.h"

#include <cstdlib>
#include <filesystem>

namespace stickbot::test {

std::string fixture(const std::string& name) { return std::string(STICKBOT_SOURCE_DIR) + "/tests/fixtures/" + name; }

std::string shared_dir() {
  namespace fs = std::filesystem;
  if (const char* e = std::getenv("STICKBOT_SHARED")) return fs::is_directory(e) ? std::string(e) : std::string();
  const fs::path p = fs::path(STICKBOT_SOURCE_DIR) / ".." / "shared";
  return fs::is_directory(p) ? fs::canonical(p).string() : std::string();
}

std::string binary_dir() { return STICKBOT_BINARY_DIR; }

}  // namespace stickbot::test

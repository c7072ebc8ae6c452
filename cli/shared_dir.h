// cli/shared_dir.h — where the benchmarks find ../shared (real mocap and robots): --shared, else
// STICKBOT_SHARED, else a "shared" folder beside the working directory or one of its parents.
// "" when there is none (the benchmark then says so and skips those cases).
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

namespace stickbot::cli {

inline std::string find_shared(const std::string& given) {
  namespace fs = std::filesystem;
  if (!given.empty()) return given;
  if (const char* e = std::getenv("STICKBOT_SHARED")) return e;
  for (fs::path d = fs::current_path(); !d.empty(); d = d.parent_path()) {
    if (fs::is_directory(d / "shared" / "data")) return (d / "shared").string();
    if (fs::is_directory(d / ".." / "shared" / "data")) return fs::canonical(d / ".." / "shared").string();
    if (d == d.root_path()) break;
  }
  return "";
}

}  // namespace stickbot::cli

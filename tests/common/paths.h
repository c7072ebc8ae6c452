// tests/common/paths.h — where tests find fixtures and the shared real data.
#pragma once

#include <string>

namespace stickbot::test {

// tests/fixtures/<name> in the source tree.
std::string fixture(const std::string& name);
// ../shared next to the repository, or "" when it is absent (STICKBOT_SHARED overrides).
std::string shared_dir();
// The build directory (where build/stickbot lives).
std::string binary_dir();

}  // namespace stickbot::test

// Skips the current test, with a message, when ../shared is not there.
#define STICKBOT_REQUIRE_SHARED(var)                                                        \
  const std::string var = ::stickbot::test::shared_dir();                                  \
  if (var.empty()) GTEST_SKIP() << "../shared (real mocap data and robots) is absent; skipped"

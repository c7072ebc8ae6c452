// tests/common/cli_run.h — runs build/stickbot as a user would and captures what it printed.
#pragma once

#include <string>

namespace stickbot::test {

struct CliRun {
  int code = -1;  // exit code (-1 when killed by a signal)
  std::string out, err;
};

// Runs `stickbot ARGS` with stdin from /dev/null; stdout and stderr are captured separately.
CliRun run_stickbot(const std::string& args);

// The whole file as bytes ("" when it cannot be read).
std::string read_file(const std::string& path);

}  // namespace stickbot::test

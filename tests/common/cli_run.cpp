#include "tests/common/cli_run.h"

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "tests/common/paths.h"
#include "tests/common/temp_dir.h"

namespace stickbot::test {

std::string read_file(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

CliRun run_stickbot(const std::string& args) {
  TempDir tmp;
  const std::string o = tmp.file("stdout.txt"), e = tmp.file("stderr.txt");
  const int st = std::system((binary_dir() + "/stickbot " + args + " > " + o + " 2> " + e + " < /dev/null").c_str());
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, read_file(o), read_file(e)};
}

}  // namespace stickbot::test

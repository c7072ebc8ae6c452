// tests/infer/test_robots.h — a small synthetic robot (every joint kind, rotated origins, a
// mimic) for tests that must run without ../shared, and the paths of the real robots.
#pragma once

#include <string>
#include <vector>

namespace stickbot::test {

// base -> (revolute z) a -> (fixed, rpy) b -> (revolute, slanted axis) c -> (prismatic) d
//      -> (continuous) e; base -> (revolute, mimic of j1 * -0.5 + 0.1) m -> (fixed) tip
extern const char* const kToyUrdf;

struct RealRobot {
  std::string name, path;  // path relative to ../shared
  std::vector<std::string> probe_links;
};
std::vector<RealRobot> real_robots();

}  // namespace stickbot::test

// cli/bench_json.h — the one line format of `stickbot bench ... --json`, shared with
// ../shared/bench: {"model"|"case", "what", "batch", "value", "impl":"stickbot", "threads", ...}.
#pragma once

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace stickbot::cli {

struct BenchLine {
  std::string key = "model";  // "model" or "case"
  std::string name, what;
  long long batch = 1;
  double value = 0;
  int threads = 1;
  nlohmann::json extra = nlohmann::json::object();
};

inline void print_bench(const BenchLine& b, bool json) {
  if (json) {
    nlohmann::json j = {{b.key, b.name}, {"what", b.what}, {"batch", b.batch}, {"value", b.value},
                        {"impl", "stickbot"}, {"threads", b.threads}};
    j.update(b.extra);
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("%-8s %-26s batch %-6lld %14.2f  (%d threads)\n", b.name.c_str(), b.what.c_str(), b.batch, b.value,
                b.threads);
  }
  std::fflush(stdout);
}

// Runs fn repeatedly for at least `seconds` after `warmup` calls; returns calls per second.
template <class F>
double calls_per_second(F&& fn, double seconds, int warmup = 3) {
  for (int i = 0; i < warmup; ++i) fn();
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  long long n = 0;
  double dt = 0;
  do {
    fn();
    ++n;
    dt = std::chrono::duration<double>(clock::now() - t0).count();
  } while (dt < seconds);
  return double(n) / dt;
}

}  // namespace stickbot::cli

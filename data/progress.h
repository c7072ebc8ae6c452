// data/progress.h — a one-line progress bar on stderr ("label [#####     ] 12/40 3.1 s").
//
// Contract: thread-safe tick(); redraws at most 10 times a second; on a terminal it redraws
// in place with '\r', otherwise it prints only the final line. finish() ends the line.
#pragma once

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

namespace stickbot::data {

class Progress {
 public:
  Progress(std::string label, long total, bool enabled = true);
  void tick(long n = 1);
  void finish();
  // Ends a bar that will not finish (an error follows): a newline on a terminal, nothing otherwise.
  void abandon();

 private:
  void draw(bool final);
  std::string label_;
  long total_;
  std::atomic<long> done_{0};
  bool enabled_, tty_;
  std::mutex mu_;
  std::chrono::steady_clock::time_point start_, last_;
  bool finished_ = false;
};

}  // namespace stickbot::data

#include "data/progress.h"

#include <unistd.h>

#include <cstdio>

namespace stickbot::data {

Progress::Progress(std::string label, long total, bool enabled)
    : label_(std::move(label)), total_(total), enabled_(enabled), tty_(::isatty(2)) {
  start_ = last_ = std::chrono::steady_clock::now();
}

void Progress::tick(long n) {
  done_ += n;
  if (!enabled_ || !tty_) return;
  std::lock_guard<std::mutex> lock(mu_);
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  draw(false);
}

void Progress::draw(bool final) {
  const long d = done_, t = total_ > 0 ? total_ : 1;
  const int width = 30, full = int(width * d / t);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta = d > 0 ? secs * double(t - d) / double(d) : 0;
  std::string bar(size_t(std::max(0, std::min(width, full))), '#');
  bar.resize(width, ' ');
  std::fprintf(stderr, "%s%s [%s] %ld/%ld  %.1f s%s%s", tty_ ? "\r" : "", label_.c_str(), bar.c_str(), d, total_, secs,
               final ? "" : ("  ETA " + std::to_string(int(eta)) + " s").c_str(), final ? "\n" : "");
  std::fflush(stderr);
}

void Progress::finish() {
  if (!enabled_ || finished_) return;
  finished_ = true;
  std::lock_guard<std::mutex> lock(mu_);
  draw(true);
}

void Progress::abandon() {
  if (!enabled_ || finished_) return;
  finished_ = true;
  if (tty_) std::fprintf(stderr, "\n");
}

}  // namespace stickbot::data

#include "data/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "data/error.h"

namespace stickbot::data {

namespace {
std::string temp_name(const std::string& path) {
  static std::atomic<int> counter{0};
  return path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}
}  // namespace

AtomicPath::AtomicPath(std::string path) : path_(std::move(path)), temp_(temp_name(path_)) {}

AtomicPath::~AtomicPath() {
  if (!committed_) std::remove(temp_.c_str());
}

void AtomicPath::commit() {
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
    const std::string err = std::strerror(errno);
    std::remove(temp_.c_str());
    committed_ = true;
    fail(path_ + ": cannot write: " + err);
  }
  committed_ = true;
}

void write_file_atomic(const std::string& path, const std::string& bytes) {
  AtomicPath out(path);
  std::FILE* f = std::fopen(out.temp().c_str(), "wb");
  if (!f) fail(path + ": cannot write: " + std::strerror(errno));
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed) fail(path + ": write failed (disk full?)");
  out.commit();
}

}  // namespace stickbot::data

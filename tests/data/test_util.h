// tests/data/test_util.h — temp folders and corrupt-file generators for the data tests.
#pragma once

#include <filesystem>
#include <string>

namespace stickbot::test {

// A fresh folder under the system temp dir, removed with everything in it on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

void write_text(const std::string& path, const std::string& bytes);
std::string read_text(const std::string& path);
// Deterministic pseudo-random bytes.
std::string random_bytes(size_t n, unsigned seed);

}  // namespace stickbot::test

// tests/common/temp_dir.h — a fresh folder under the system temp dir, removed with its contents.
#pragma once

#include <string>

namespace stickbot::test {

class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// One scratch folder shared by a whole test program, removed at exit.
const std::string& scratch_dir();

}  // namespace stickbot::test

// data/atomic_file.h — outputs appear whole or not at all.
//
// Contract
//   write_file_atomic(path, bytes): writes PATH.tmp-<pid>-<n> beside PATH, then renames it over
//   PATH. On any failure the temp file is removed and DataError is thrown; PATH is untouched.
//   AtomicPath: the same for writers that need a file name (HDF5): write to temp(), then commit();
//   if commit() is never called (an exception unwound), the destructor removes the temp file.
#pragma once

#include <string>

namespace stickbot::data {

void write_file_atomic(const std::string& path, const std::string& bytes);

class AtomicPath {
 public:
  explicit AtomicPath(std::string path);
  ~AtomicPath();
  AtomicPath(const AtomicPath&) = delete;
  AtomicPath& operator=(const AtomicPath&) = delete;
  const std::string& temp() const { return temp_; }
  const std::string& path() const { return path_; }
  void commit();

 private:
  std::string path_, temp_;
  bool committed_ = false;
};

}  // namespace stickbot::data

// data/npz.h — numpy .npz archives written without zlib: a ZIP of uncompressed .npy files.
//
// Contract
//   NpzWriter collects arrays (little-endian float32, float64, int32, uint8, or fixed-width
//   unicode strings '<U n') with their shapes and writes a ZIP (stored, CRC-32, no ZIP64, so each
//   member and the whole file must stay below 4 GiB) atomically. numpy.load reads it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace stickbot::data {

class NpzWriter {
 public:
  void add(const std::string& name, const std::vector<float>& v, const std::vector<size_t>& shape);
  void add(const std::string& name, const std::vector<double>& v, const std::vector<size_t>& shape);
  void add(const std::string& name, const std::vector<int32_t>& v, const std::vector<size_t>& shape);
  void add(const std::string& name, const std::vector<uint8_t>& v, const std::vector<size_t>& shape);
  void add(const std::string& name, const std::vector<std::string>& v);  // 1-D unicode array
  std::string bytes() const;
  void write(const std::string& path) const;

 private:
  void add_raw(const std::string& name, const std::string& descr, const void* data, size_t bytes,
               const std::vector<size_t>& shape, size_t count);
  struct Member {
    std::string name, data;
  };
  std::vector<Member> members_;
};

uint32_t crc32(const void* data, size_t n, uint32_t crc = 0);

}  // namespace stickbot::data

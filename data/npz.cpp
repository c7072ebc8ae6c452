#include "data/npz.h"

#include <cstring>

#include "data/atomic_file.h"
#include "data/error.h"

namespace stickbot::data {

uint32_t crc32(const void* data, size_t n, uint32_t crc) {
  static uint32_t table[256];
  static bool init = [] {
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      table[i] = c;
    }
    return true;
  }();
  (void)init;
  const uint8_t* p = static_cast<const uint8_t*>(data);
  crc = ~crc;
  for (size_t i = 0; i < n; ++i) crc = table[(crc ^ p[i]) & 0xff] ^ (crc >> 8);
  return ~crc;
}

void NpzWriter::add_raw(const std::string& name, const std::string& descr, const void* data, size_t bytes,
                        const std::vector<size_t>& shape, size_t count) {
  size_t n = 1;
  for (size_t d : shape) n *= d;
  if (n != count) fail("npz writer: array " + name + " has " + std::to_string(count) + " values, its shape says " + std::to_string(n));
  std::string sh = "(";
  for (size_t i = 0; i < shape.size(); ++i) sh += std::to_string(shape[i]) + (shape.size() == 1 ? "," : (i + 1 < shape.size() ? ", " : ""));
  sh += ")";
  std::string header = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + sh + ", }";
  // magic (6) + version (2) + header length (2) + header, padded with spaces to 64 bytes, '\n' last
  const size_t total = 10 + header.size() + 1;
  header += std::string((64 - total % 64) % 64, ' ') + "\n";
  std::string npy = "\x93NUMPY";
  npy += char(1);
  npy += char(0);
  npy += char(header.size() & 0xff);
  npy += char((header.size() >> 8) & 0xff);
  npy += header;
  npy.append(static_cast<const char*>(data), bytes);
  members_.push_back({name + ".npy", std::move(npy)});
}

void NpzWriter::add(const std::string& n, const std::vector<float>& v, const std::vector<size_t>& s) {
  add_raw(n, "<f4", v.data(), v.size() * 4, s, v.size());
}
void NpzWriter::add(const std::string& n, const std::vector<double>& v, const std::vector<size_t>& s) {
  add_raw(n, "<f8", v.data(), v.size() * 8, s, v.size());
}
void NpzWriter::add(const std::string& n, const std::vector<int32_t>& v, const std::vector<size_t>& s) {
  add_raw(n, "<i4", v.data(), v.size() * 4, s, v.size());
}
void NpzWriter::add(const std::string& n, const std::vector<uint8_t>& v, const std::vector<size_t>& s) {
  add_raw(n, "|u1", v.data(), v.size(), s, v.size());
}
void NpzWriter::add(const std::string& n, const std::vector<std::string>& v) {
  size_t w = 1;
  for (const auto& s : v) w = std::max(w, s.size());
  std::vector<uint32_t> u(v.size() * w, 0);  // UTF-32; our names are ASCII
  for (size_t i = 0; i < v.size(); ++i)
    for (size_t k = 0; k < v[i].size(); ++k) u[i * w + k] = uint8_t(v[i][k]);
  add_raw(n, "<U" + std::to_string(w), u.data(), u.size() * 4, {v.size()}, v.size());
}

namespace {
void put16(std::string& o, uint32_t v) {
  o += char(v & 0xff);
  o += char((v >> 8) & 0xff);
}
void put32(std::string& o, uint32_t v) {
  put16(o, v & 0xffff);
  put16(o, v >> 16);
}
}  // namespace

std::string NpzWriter::bytes() const {
  std::string out, central;
  for (const auto& m : members_) {
    if (m.data.size() >= 0xffffffffull || out.size() >= 0xffffffffull) fail("npz writer: archive larger than 4 GiB (no ZIP64)");
    const uint32_t crc = crc32(m.data.data(), m.data.size());
    const uint32_t offset = uint32_t(out.size());
    // local file header
    put32(out, 0x04034b50);
    put16(out, 20);  // version needed
    put16(out, 0);   // flags
    put16(out, 0);   // stored
    put16(out, 0);   // time
    put16(out, 0x21);  // date 1980-01-01
    put32(out, crc);
    put32(out, uint32_t(m.data.size()));
    put32(out, uint32_t(m.data.size()));
    put16(out, uint32_t(m.name.size()));
    put16(out, 0);
    out += m.name;
    out += m.data;
    // central directory entry
    put32(central, 0x02014b50);
    put16(central, 20);
    put16(central, 20);
    put16(central, 0);
    put16(central, 0);
    put16(central, 0);
    put16(central, 0x21);
    put32(central, crc);
    put32(central, uint32_t(m.data.size()));
    put32(central, uint32_t(m.data.size()));
    put16(central, uint32_t(m.name.size()));
    put16(central, 0);
    put16(central, 0);
    put16(central, 0);
    put16(central, 0);
    put32(central, 0);
    put32(central, offset);
    central += m.name;
  }
  if (members_.size() > 0xffff) fail("npz writer: too many arrays");
  const uint32_t cd_offset = uint32_t(out.size());
  out += central;
  put32(out, 0x06054b50);
  put16(out, 0);
  put16(out, 0);
  put16(out, uint32_t(members_.size()));
  put16(out, uint32_t(members_.size()));
  put32(out, uint32_t(central.size()));
  put32(out, cd_offset);
  put16(out, 0);
  return out;
}

void NpzWriter::write(const std::string& path) const { write_file_atomic(path, bytes()); }

}  // namespace stickbot::data

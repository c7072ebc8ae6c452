#include "data/error.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace stickbot::data {

void fail(const std::string& message) { throw DataError(message); }

void fail_at_line(const std::string& file, long line, const std::string& message) {
  throw DataError(file + ":" + std::to_string(line) + ": " + message);
}

void fail_at_byte(const std::string& file, uint64_t offset, const std::string& message) {
  throw DataError(file + ": byte " + std::to_string(offset) + ": " + message);
}

std::string read_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) fail(path + ": cannot open: " + std::strerror(errno));
  std::string out;
  char buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
  const bool bad = std::ferror(f);
  std::fclose(f);
  if (bad) fail(path + ": read error");
  return out;
}

std::string quote_token(const std::string& token) {
  if (token.empty()) return "<end of line>";
  std::string s;
  for (char c : token.substr(0, 40)) s += (c >= 32 && c < 127) ? c : '?';
  if (token.size() > 40) s += "...";
  return "'" + s + "'";
}

}  // namespace stickbot::data

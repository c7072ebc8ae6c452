// data/error.h — the one error type of data/: bad input, named precisely.
//
// Contract
//   Every reader throws DataError (a std::runtime_error, so the CLI maps it to exit code 2) with a
//   one-line message "FILE:LINE: expected X, got Y" for text formats and
//   "FILE: byte N: expected X, got Y" for binary formats. Callers never see a partial result.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace stickbot::data {

class DataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] void fail(const std::string& message);
[[noreturn]] void fail_at_line(const std::string& file, long line, const std::string& message);
[[noreturn]] void fail_at_byte(const std::string& file, uint64_t offset, const std::string& message);

// Reads a whole file into memory; fails with a DataError naming the file when it cannot.
std::string read_file(const std::string& path);

// A short printable rendering of a token for error messages ("<end of file>" when empty).
std::string quote_token(const std::string& token);

}  // namespace stickbot::data

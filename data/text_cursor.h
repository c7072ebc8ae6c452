// data/text_cursor.h — line and token reader for the text formats (ASF, AMC, BVH, TRC, CSV).
//
// Contract
//   Walks an in-memory text line by line (LF or CRLF), splits lines into tokens at spaces, tabs
//   (and optionally one separator character such as ','), and parses numbers with
//   std::from_chars (no locale, no allocation). Every failure throws DataError
//   "FILE:LINE: expected WHAT, got TOKEN".
#pragma once

#include <string>
#include <string_view>

namespace stickbot::data {

class TextCursor {
 public:
  TextCursor(std::string file, std::string_view text) : file_(std::move(file)), text_(text) {}

  // Moves to the next line; false at the end of the text. Lines keep no '\r' or '\n'.
  bool next_line();
  // Moves to the next line that has a token; false at the end of the text.
  bool next_nonempty_line();
  std::string_view line() const { return line_; }
  long line_number() const { return line_no_; }
  const std::string& file() const { return file_; }
  bool at_end() const { return pos_ >= text_.size(); }

  // Next whitespace-delimited token of the current line, "" when there is none.
  std::string_view next_token();
  // Next token, or a failure naming `what`.
  std::string_view token(const char* what);
  // Next token as a finite number, or a failure naming `what`.
  double number(const char* what);
  long integer(const char* what);
  // Re-reads the current line from its first token.
  void rewind_line() { col_ = 0; }
  // True when only whitespace is left on the current line.
  bool line_done();
  // The rest of the current line after leading whitespace.
  std::string_view rest();

  [[noreturn]] void fail(const std::string& message) const;

 private:
  std::string file_;
  std::string_view text_;
  size_t pos_ = 0;
  std::string_view line_;
  size_t col_ = 0;
  long line_no_ = 0;
};

// Parses a whole token as a double (accepting "nan"/"inf" only when allow_nonfinite). False on failure.
bool parse_double(std::string_view token, double& out, bool allow_nonfinite = false);
bool parse_long(std::string_view token, long& out);
// Lower-cased copy.
std::string lower(std::string_view s);
std::string_view trim(std::string_view s);

}  // namespace stickbot::data

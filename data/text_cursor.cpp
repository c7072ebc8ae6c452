#include "data/text_cursor.h"

#include <charconv>
#include <cmath>

#include "data/error.h"

namespace stickbot::data {

namespace {
inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }
}  // namespace

bool TextCursor::next_line() {
  if (pos_ >= text_.size()) {
    line_ = {};
    col_ = 0;
    return false;
  }
  size_t end = text_.find('\n', pos_);
  if (end == std::string_view::npos) end = text_.size();
  size_t stop = end;
  if (stop > pos_ && text_[stop - 1] == '\r') --stop;
  line_ = text_.substr(pos_, stop - pos_);
  pos_ = end + 1;
  col_ = 0;
  ++line_no_;
  return true;
}

bool TextCursor::next_nonempty_line() {
  while (next_line()) {
    if (!line_done()) return true;
  }
  return false;
}

std::string_view TextCursor::next_token() {
  while (col_ < line_.size() && is_space(line_[col_])) ++col_;
  const size_t start = col_;
  while (col_ < line_.size() && !is_space(line_[col_])) ++col_;
  return line_.substr(start, col_ - start);
}

std::string_view TextCursor::token(const char* what) {
  std::string_view t = next_token();
  if (t.empty()) fail(std::string("expected ") + what + ", got <end of line>");
  return t;
}

double TextCursor::number(const char* what) {
  std::string_view t = next_token();
  double v;
  if (!parse_double(t, v)) fail(std::string("expected ") + what + " (a finite number), got " + quote_token(std::string(t)));
  return v;
}

long TextCursor::integer(const char* what) {
  std::string_view t = next_token();
  long v;
  if (!parse_long(t, v)) fail(std::string("expected ") + what + " (an integer), got " + quote_token(std::string(t)));
  return v;
}

bool TextCursor::line_done() {
  while (col_ < line_.size() && is_space(line_[col_])) ++col_;
  return col_ >= line_.size();
}

std::string_view TextCursor::rest() {
  line_done();
  return line_.substr(col_);
}

void TextCursor::fail(const std::string& message) const { fail_at_line(file_, line_no_, message); }

bool parse_double(std::string_view t, double& out, bool allow_nonfinite) {
  if (t.empty()) return false;
  const char* b = t.data();
  const char* e = b + t.size();
  if (*b == '+') ++b;  // from_chars rejects a leading '+', some writers emit it
  auto r = std::from_chars(b, e, out);
  if (r.ec != std::errc() || r.ptr != e) return false;
  return allow_nonfinite || std::isfinite(out);
}

bool parse_long(std::string_view t, long& out) {
  if (t.empty()) return false;
  const char* b = t.data();
  const char* e = b + t.size();
  if (*b == '+') ++b;
  auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e;
}

std::string lower(std::string_view s) {
  std::string o(s);
  for (char& c : o) c = (c >= 'A' && c <= 'Z') ? char(c - 'A' + 'a') : c;
  return o;
}

std::string_view trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && (is_space(s[b]) || s[b] == '\n')) ++b;
  while (e > b && (is_space(s[e - 1]) || s[e - 1] == '\n')) --e;
  return s.substr(b, e - b);
}

}  // namespace stickbot::data

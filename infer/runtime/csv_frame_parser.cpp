#include "infer/runtime/csv_frame_parser.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace stickbot::infer {

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

// One field [b, e) as a number; missing = NaN. Returns false when it is not a number.
bool field_value(const char* b, const char* e, double& v) {
  while (b < e && is_space(*b)) ++b;
  while (e > b && is_space(e[-1])) --e;
  if (b == e) {
    v = NAN;
    return true;
  }
  const size_t n = size_t(e - b);
  if ((n == 3 && strncasecmp(b, "nan", 3) == 0) || (n == 4 && strncasecmp(b, "null", 4) == 0)) {
    v = NAN;
    return true;
  }
  char buf[64];
  if (n >= sizeof buf) return false;
  std::memcpy(buf, b, n);
  buf[n] = 0;
  char* stop = nullptr;
  errno = 0;
  v = std::strtod(buf, &stop);
  return stop == buf + n;
}

}  // namespace

ParseResult CsvFrameParser::parse(const char* begin, const char* end, InputFrame& out) {
  out.clear();
  const char* p = begin;
  while (p < end && is_space(*p)) ++p;
  if (p == end) return {ParseStatus::Blank, "blank line"};
  const bool first = first_line_;
  first_line_ = false;
  // fields
  int index = 0, given = 0;
  const int K = keypoints_, per = dims_;  // values per keypoint without confidence
  double row_first = NAN;
  // Count the fields first: the row's width says whether it carries confidences.
  int fields = 1;
  for (const char* c = begin; c < end; ++c) fields += *c == ',';
  const int values = fields - 1;
  int stride = per;
  if (values == K * (per + 1)) stride = per + 1;
  else if (values != K * per) {
    if (first) {  // a header has names, not numbers
      const char* comma = static_cast<const char*>(std::memchr(begin, ',', size_t(end - begin)));
      double v;
      if (!field_value(begin, comma ? comma : end, v)) return {ParseStatus::Blank, "header"};
    }
    return {ParseStatus::Malformed, dims_ == 2 ? "csv: expected t then u,v (or u,v,conf) per keypoint"
                                               : "csv: expected t then x,y,z (or x,y,z,conf) per keypoint"};
  }
  const char* b = begin;
  for (;;) {
    const char* e = static_cast<const char*>(std::memchr(b, ',', size_t(end - b)));
    if (!e) e = end;
    double v;
    if (!field_value(b, e, v)) {
      if (first && index == 0) return {ParseStatus::Blank, "header"};
      out.clear();
      return {ParseStatus::Malformed, "csv: a field is not a number"};
    }
    if (index == 0) {
      row_first = v;
    } else {
      const int k = (index - 1) / stride, d = (index - 1) % stride;
      if (d < per) out.values[size_t(k) * 3 + d] = v;
      else out.confidence[size_t(k)] = std::isnan(v) ? 0.0 : v;
      ++given;
    }
    ++index;
    if (e == end) break;
    b = e + 1;
  }
  out.t = row_first;
  out.dims = dims_;
  out.count = K;
  (void)given;
  return {};
}

}  // namespace stickbot::infer

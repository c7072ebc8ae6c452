#include <algorithm>
#include <charconv>
#include <cmath>

#include "data/error.h"
#include "data/marker_tables.h"
#include "data/text_cursor.h"

namespace stickbot::data {

namespace {

// Splits a line at `sep` (cells keep inner spaces, trimmed).
std::vector<std::string_view> split(std::string_view line, char sep) {
  std::vector<std::string_view> out;
  size_t b = 0;
  while (true) {
    const size_t e = line.find(sep, b);
    out.push_back(trim(line.substr(b, e == std::string_view::npos ? std::string_view::npos : e - b)));
    if (e == std::string_view::npos) break;
    b = e + 1;
  }
  return out;
}

double unit_scale(const std::string& u, const TextCursor& c) {
  const std::string l = lower(u);
  if (l == "mm") return 0.001;
  if (l == "cm") return 0.01;
  if (l == "m") return 1.0;
  c.fail("expected Units mm, cm or m, got " + quote_token(u));
}

}  // namespace

MarkerTable read_trc(const std::string& path) { return parse_trc(path, read_file(path)); }

MarkerTable parse_trc(const std::string& source, const std::string& text) {
  MarkerTable m;
  m.source = source;
  m.up_axis = "y";
  TextCursor c(source, text);
  if (!c.next_line() || lower(c.next_token()) != "pathfiletype") c.fail("expected 'PathFileType' (is this a TRC file?)");
  if (!c.next_line()) c.fail("expected the TRC header names line");
  const auto keys = split(c.line(), '\t');
  if (!c.next_line()) c.fail("expected the TRC header values line");
  const auto vals = split(c.line(), '\t');
  double rate = 0, scale = 0.001;
  long frames = -1, markers = -1;
  for (size_t i = 0; i < keys.size() && i < vals.size(); ++i) {
    const std::string k = lower(keys[i]);
    if (k == "datarate" && !parse_double(vals[i], rate)) c.fail("expected a DataRate number, got " + quote_token(std::string(vals[i])));
    if (k == "numframes" && !parse_long(vals[i], frames)) c.fail("expected a NumFrames integer, got " + quote_token(std::string(vals[i])));
    if (k == "nummarkers" && !parse_long(vals[i], markers)) c.fail("expected a NumMarkers integer, got " + quote_token(std::string(vals[i])));
    if (k == "units") {
      scale = unit_scale(std::string(vals[i]), c);
      m.source_units = std::string(vals[i]);
    }
  }
  if (!(rate > 0)) c.fail("expected a positive DataRate");
  if (frames < 0 || markers < 0) c.fail("expected NumFrames and NumMarkers in the header");
  if (markers > 100000 || frames > 100000000) c.fail("implausible NumFrames/NumMarkers");
  m.rate = rate;
  if (!c.next_line()) c.fail("expected the marker names line (Frame# Time names...)");
  const auto names = split(c.line(), '\t');
  if (names.size() < 2 || lower(names[0]) != "frame#") c.fail("expected 'Frame#' starting the marker names line");
  for (size_t i = 2; i < names.size(); ++i)
    if (!names[i].empty()) m.labels.emplace_back(names[i]);
  if (long(m.labels.size()) != markers)
    c.fail("expected " + std::to_string(markers) + " marker names (NumMarkers), got " + std::to_string(m.labels.size()));
  if (!c.next_line()) c.fail("expected the X1 Y1 Z1 ... line");
  m.frames = 0;
  m.positions.reserve(std::min(size_t(frames) * size_t(markers), text.size() / 2));
  const size_t M = m.labels.size();
  while (c.next_line()) {
    if (trim(c.line()).empty()) continue;
    const auto cells = split(c.line(), '\t');
    if (cells.size() < 2 + 3 * M)
      c.fail("expected " + std::to_string(2 + 3 * M) + " tab-separated cells (Frame#, Time, 3 per marker), got " +
             std::to_string(cells.size()));
    for (size_t i = 2 + 3 * M; i < cells.size(); ++i)
      if (!cells[i].empty()) c.fail("expected " + std::to_string(2 + 3 * M) + " cells, got more");
    for (size_t k = 0; k < M; ++k) {
      Eigen::Vector3d p;
      int empty = 0;
      for (int a = 0; a < 3; ++a) {
        const std::string_view cell = cells[2 + 3 * k + a];
        if (cell.empty()) {
          ++empty;
          p[a] = NAN;
        } else if (!parse_double(cell, p[a], true)) {
          c.fail("expected a number or an empty cell for marker " + m.labels[k] + ", got " + quote_token(std::string(cell)));
        }
      }
      if (empty || !p.allFinite()) p.setConstant(NAN);
      else p *= scale;
      m.positions.push_back(p);
    }
    ++m.frames;
  }
  if (m.frames != frames)
    fail(source + ": expected " + std::to_string(frames) + " data lines (NumFrames), got " + std::to_string(m.frames) + " (truncated?)");
  return m;
}

std::string format_trc(const MarkerTable& m) {
  auto num = [](double v) {
    char b[32];
    auto r = std::to_chars(b, b + 32, v);
    return std::string(b, r.ptr);
  };
  std::string o = "PathFileType\t4\t(X/Y/Z)\t" + m.source + "\n";
  o += "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n";
  o += num(m.rate) + "\t" + num(m.rate) + "\t" + std::to_string(m.frames) + "\t" + std::to_string(m.markers()) + "\tm\t" +
       num(m.rate) + "\t1\t" + std::to_string(m.frames) + "\n";
  o += "Frame#\tTime";
  for (const auto& l : m.labels) o += "\t" + l + "\t\t";
  o += "\n\t";
  for (int k = 0; k < m.markers(); ++k)
    for (const char* a : {"X", "Y", "Z"}) o += "\t" + std::string(a) + std::to_string(k + 1);
  o += "\n\n";
  for (int t = 0; t < m.frames; ++t) {
    o += std::to_string(t + 1) + "\t" + num(t / m.rate);
    for (int k = 0; k < m.markers(); ++k)
      for (int a = 0; a < 3; ++a) {
        const double v = m.at(t, k)[a];
        o += "\t";
        if (std::isfinite(v)) o += num(v);
      }
    o += "\n";
  }
  return o;
}

}  // namespace stickbot::data

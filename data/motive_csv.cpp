#include <cmath>
#include <map>

#include "data/error.h"
#include "data/marker_tables.h"
#include "data/text_cursor.h"

namespace stickbot::data {

namespace {

std::vector<std::string_view> split_csv(std::string_view line) {
  std::vector<std::string_view> out;
  size_t b = 0;
  while (true) {
    const size_t e = line.find(',', b);
    std::string_view cell = trim(line.substr(b, e == std::string_view::npos ? std::string_view::npos : e - b));
    if (cell.size() >= 2 && cell.front() == '"' && cell.back() == '"') cell = cell.substr(1, cell.size() - 2);
    out.push_back(cell);
    if (e == std::string_view::npos) break;
    b = e + 1;
  }
  return out;
}

}  // namespace

MarkerTable read_motive_csv(const std::string& path) { return parse_motive_csv(path, read_file(path)); }

MarkerTable parse_motive_csv(const std::string& source, const std::string& text) {
  MarkerTable m;
  m.source = source;
  m.up_axis = "y";
  TextCursor c(source, text);
  if (!c.next_line()) c.fail("expected the Motive metadata row (Format Version,...), got an empty file");
  const auto meta = split_csv(c.line());
  if (meta.empty() || lower(meta[0]) != "format version")
    c.fail("expected 'Format Version' starting a Motive CSV export, got " + quote_token(std::string(meta.empty() ? "" : meta[0])));
  double rate = 0, scale = 1;
  for (size_t i = 0; i + 1 < meta.size(); i += 2) {
    const std::string k = lower(meta[i]);
    if (k == "export frame rate" || (k == "capture frame rate" && rate == 0)) {
      if (!parse_double(meta[i + 1], rate)) c.fail("expected a frame rate number, got " + quote_token(std::string(meta[i + 1])));
    }
    if (k == "length units") {
      const std::string u = lower(meta[i + 1]);
      m.source_units = std::string(meta[i + 1]);
      scale = u == "millimeters" ? 0.001 : u == "centimeters" ? 0.01 : u == "meters" ? 1.0 : -1.0;
      if (scale < 0) c.fail("expected Length Units Meters, Centimeters or Millimeters, got " + quote_token(std::string(meta[i + 1])));
    }
  }
  if (!(rate > 0)) c.fail("expected 'Export Frame Rate' in the metadata row");
  m.rate = rate;
  std::vector<std::string> type, name, kind, axis;
  while (true) {
    if (!c.next_line()) c.fail("expected the 'Frame,Time (Seconds),X,Y,Z,...' header row");
    const auto cells = split_csv(c.line());
    if (cells.empty() || (cells.size() == 1 && cells[0].empty())) continue;
    const std::string first = lower(cells[0]);
    const std::string second = cells.size() > 1 ? lower(cells[1]) : "";
    auto keep = [&](std::vector<std::string>& v) { v.assign(cells.begin(), cells.end()); };
    if (first == "frame") {
      std::vector<std::string> v(cells.begin(), cells.end());
      axis = v;
      break;
    }
    if (second == "type" || first == "type") keep(type);
    else if (second == "name" || first == "name") keep(name);
    else if (second == "id" || first == "id" || second == "parent" || first == "parent") {
    } else keep(kind);  // "", "", Position, Position, ...
  }
  if (name.empty()) c.fail("expected a 'Name' row before the header row");
  const size_t N = axis.size();
  struct Col { size_t x; std::string label; };
  std::vector<Col> cols;
  std::map<std::string, int> used;
  for (size_t i = 2; i + 2 < N; ++i) {
    const std::string k = i < kind.size() ? lower(kind[i]) : "position";
    const std::string ty = i < type.size() ? lower(type[i]) : "marker";
    if (k != "position" || lower(axis[i]) != "x" || lower(axis[i + 1]) != "y" || lower(axis[i + 2]) != "z") continue;
    if (ty.find("marker") == std::string::npos && ty != "rigid body" && ty != "bone") continue;
    std::string label = i < name.size() ? name[i] : "";
    if (label.empty()) label = "marker" + std::to_string(cols.size() + 1);
    if (used[label]++) label += "_" + std::to_string(used[label]);
    cols.push_back({i, label});
    i += 2;
  }
  if (cols.empty()) c.fail("expected Position X,Y,Z columns of markers in the header row");
  for (const auto& col : cols) m.labels.push_back(col.label);
  while (c.next_line()) {
    if (trim(c.line()).empty()) continue;
    const auto cells = split_csv(c.line());
    if (cells.size() > N || cells.size() < cols.back().x + 1)
      c.fail("expected " + std::to_string(N) + " cells as in the header row, got " + std::to_string(cells.size()));
    for (const auto& col : cols) {
      Eigen::Vector3d p;
      bool missing = false;
      for (int a = 0; a < 3; ++a) {
        const std::string_view cell = col.x + a < cells.size() ? cells[col.x + a] : std::string_view();
        if (cell.empty()) missing = true;
        else if (!parse_double(cell, p[a], true))
          c.fail("expected a number or an empty cell for " + col.label + ", got " + quote_token(std::string(cell)));
      }
      if (missing || !p.allFinite()) p.setConstant(NAN);
      else p *= scale;
      m.positions.push_back(p);
    }
    ++m.frames;
  }
  if (m.frames == 0) fail(source + ": expected data rows after the header row, got none");
  return m;
}

}  // namespace stickbot::data

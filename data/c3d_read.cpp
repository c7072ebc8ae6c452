#include <cmath>
#include <cstring>

#include "data/c3d.h"
#include "data/error.h"
#include "data/text_cursor.h"

namespace stickbot::data {

namespace {

std::string upper(std::string s) {
  for (char& c : s) c = (c >= 'a' && c <= 'z') ? char(c - 'a' + 'A') : c;
  return s;
}

std::string rtrim(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  return s;
}

struct Reader {
  const std::string& src;
  const uint8_t* data;
  size_t size;
  Processor proc = Processor::Intel;

  void need(size_t off, size_t n, const char* what) const {
    if (off > size || n > size - off)
      fail_at_byte(src, off, std::string("expected ") + what + " (" + std::to_string(n) + " bytes), got the end of the file (" +
                                 std::to_string(size) + " bytes; truncated?)");
  }
  int16_t i16(size_t off, const char* what) const { need(off, 2, what); return load_i16(data + off, proc); }
  uint16_t u16(size_t off, const char* what) const { need(off, 2, what); return load_u16(data + off, proc); }
  float f32(size_t off, const char* what) const { need(off, 4, what); return load_f32(data + off, proc); }
  int8_t i8(size_t off, const char* what) const { need(off, 1, what); return int8_t(data[off]); }
  uint8_t u8(size_t off, const char* what) const { need(off, 1, what); return data[off]; }
};

double number_or(const C3dFile& c, const char* g, const char* n, double fallback) {
  const C3dParameter* p = c.param(g, n);
  return (p && !p->numbers.empty()) ? p->numbers[0] : fallback;
}

}  // namespace

const C3dParameter* C3dFile::param(const std::string& group, const std::string& name) const {
  const std::string G = upper(group), N = upper(name);
  for (const auto& p : parameters)
    if (p.group == G && p.name == N) return &p;
  return nullptr;
}

C3dFile read_c3d(const std::string& path, bool allow_truncated) { return parse_c3d(path, read_file(path), allow_truncated); }

C3dFile parse_c3d(const std::string& source, const std::string& bytes, bool allow_truncated) {
  C3dFile c;
  c.source = source;
  Reader r{source, reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()};
  if (bytes.size() < 512) fail_at_byte(source, bytes.size(), "expected a 512-byte C3D header, got " + std::to_string(bytes.size()) + " bytes");
  const int param_block = r.u8(0, "parameter block number");
  if (r.u8(1, "key byte") != 0x50)
    fail_at_byte(source, 1, "expected the C3D key byte 0x50, got " + std::to_string(int(r.u8(1, ""))) + " (is this a C3D file?)");
  if (param_block < 1) fail_at_byte(source, 0, "expected a parameter block number >= 1, got 0");
  const size_t poff = size_t(param_block - 1) * 512;
  r.need(poff, 4, "the parameter section header");
  const int ptype = r.u8(poff + 3, "processor type");
  if (ptype < 84 || ptype > 86)
    fail_at_byte(source, poff + 3, "expected processor type 84 (Intel), 85 (DEC) or 86 (SGI/MIPS), got " + std::to_string(ptype));
  c.processor = Processor(ptype);
  r.proc = c.processor;
  const int nblocks = r.u8(poff + 2, "parameter block count");

  // header
  c.header_points = r.u16(2, "point count");
  c.header_analog_per_frame = r.u16(4, "analog measurements per frame");
  c.first_frame = r.u16(6, "first frame");
  c.last_frame = r.u16(8, "last frame");
  c.max_gap = r.u16(10, "max interpolation gap");
  c.header_scale = r.f32(12, "scale factor");
  c.data_start = r.u16(16, "data start block");
  c.header_analog_samples = r.u16(18, "analog samples per frame");
  c.header_rate = r.f32(20, "frame rate");

  // parameters
  const size_t pend = std::min(bytes.size(), poff + size_t(std::max(nblocks, 1)) * 512);
  size_t off = poff + 4;
  std::vector<std::pair<int, std::string>> groups;  // id -> name
  struct Pending { C3dParameter p; int gid; size_t at; };
  std::vector<Pending> params;
  while (off + 2 <= pend) {
    const size_t rec = off;
    const int nchars = std::abs(int(r.i8(off, "parameter name length")));
    const int id = r.i8(off + 1, "group id");
    if (nchars == 0 || id == 0) break;
    r.need(off + 2, size_t(nchars) + 2, "a parameter name and next-record offset");
    std::string name = upper(std::string(bytes.data() + off + 2, size_t(nchars)));
    const size_t link = off + 2 + size_t(nchars);
    const int next = r.i16(link, "next-record offset");
    size_t q = link + 2;
    if (id < 0) {
      const int dl = r.u8(q, "group description length");
      r.need(q + 1, size_t(dl), "group description");
      groups.push_back({-id, name});
    } else {
      C3dParameter p;
      p.name = name;
      p.type = r.i8(q, "parameter data type");
      if (p.type != -1 && p.type != 1 && p.type != 2 && p.type != 4)
        fail_at_byte(source, q, "expected parameter type -1, 1, 2 or 4 for " + name + ", got " + std::to_string(p.type));
      const int nd = r.u8(q + 1, "parameter dimension count");
      r.need(q + 2, size_t(nd), "parameter dimensions");
      size_t count = 1;
      for (int d = 0; d < nd; ++d) {
        p.dims.push_back(r.u8(q + 2 + d, "dimension"));
        count *= size_t(p.dims.back());
        if (count > bytes.size()) fail_at_byte(source, q + 2 + d, "expected parameter " + name + " to fit in the file, its dimensions say more");
      }
      q += 2 + size_t(nd);
      const size_t elem = size_t(std::abs(p.type));
      r.need(q, count * elem, ("data of parameter " + name).c_str());
      if (p.type == -1) {
        const int len = nd == 0 ? 1 : p.dims[0];
        const size_t n = len == 0 ? 0 : count / size_t(len);
        for (size_t i = 0; i < n; ++i) p.strings.push_back(rtrim(std::string(bytes.data() + q + i * size_t(len), size_t(len))));
        if (nd <= 1) {  // a single string
          p.strings.assign(1, rtrim(std::string(bytes.data() + q, count)));
        }
      } else {
        p.numbers.resize(count);
        for (size_t i = 0; i < count; ++i) {
          const size_t at = q + i * elem;
          if (p.type == 1) p.numbers[i] = double(int8_t(r.data[at]));
          else if (p.type == 2) p.numbers[i] = double(load_i16(r.data + at, c.processor));
          else p.numbers[i] = double(load_f32(r.data + at, c.processor));
        }
      }
      q += count * elem;
      const int dl = r.u8(q, "parameter description length");
      r.need(q + 1, size_t(dl), "parameter description");
      p.description = std::string(bytes.data() + q + 1, size_t(dl));
      params.push_back({std::move(p), id, rec});
    }
    if (next <= 0) break;
    off = link + size_t(next);
  }
  for (auto& pp : params) {
    std::string g;
    for (auto& [gid, gname] : groups)
      if (gid == pp.gid) g = gname;
    if (g.empty()) g = "GROUP" + std::to_string(pp.gid);
    pp.p.group = g;
    c.parameters.push_back(std::move(pp.p));
  }

  // resolve
  c.points = int(number_or(c, "POINT", "USED", c.header_points));
  if (c.points < 0) c.points += 65536;  // stored as a signed word
  c.point_scale = number_or(c, "POINT", "SCALE", c.header_scale);
  c.float_data = c.point_scale < 0;
  c.point_rate = number_or(c, "POINT", "RATE", c.header_rate);
  int frames = c.last_frame - c.first_frame + 1;
  if (const C3dParameter* p = c.param("POINT", "FRAMES"); p && !p->numbers.empty()) {
    double f = p->numbers[0];
    if (p->type == 2 && f < 0) f += 65536;
    if (f > frames) frames = int(f);  // the header's 16-bit last frame overflows on long trials
  }
  if (frames < 0) fail_at_byte(source, 8, "expected last frame >= first frame, got " + std::to_string(c.first_frame) + ".." + std::to_string(c.last_frame));
  c.frames = frames;
  c.analog_channels = int(number_or(c, "ANALOG", "USED", 0));
  if (c.analog_channels < 0) c.analog_channels += 65536;
  c.analog_rate = number_or(c, "ANALOG", "RATE", 0);
  if (c.analog_channels > 0) {
    c.analog_samples = c.header_analog_samples;
    if (c.analog_samples == 0 && c.point_rate > 0) c.analog_samples = int(std::lround(c.analog_rate / c.point_rate));
    if (c.analog_rate == 0) c.analog_rate = c.point_rate * c.analog_samples;
    if (c.header_analog_per_frame != 0 && c.header_analog_per_frame != c.analog_channels * c.analog_samples)
      fail_at_byte(source, 4, "expected analog measurements per frame = ANALOG:USED x samples = " +
                                  std::to_string(c.analog_channels * c.analog_samples) + ", got " +
                                  std::to_string(c.header_analog_per_frame));
  }
  if (const C3dParameter* p = c.param("POINT", "LABELS")) c.labels = p->strings;
  for (int k = 2; k < 100 && int(c.labels.size()) < c.points; ++k) {  // LABELS2, LABELS3 when > 255 points
    const C3dParameter* p = c.param("POINT", "LABELS" + std::to_string(k));
    if (!p) break;
    c.labels.insert(c.labels.end(), p->strings.begin(), p->strings.end());
  }
  c.labels.resize(size_t(c.points));
  for (int i = 0; i < c.points; ++i)
    if (c.labels[i].empty()) c.labels[i] = "point" + std::to_string(i + 1);
  if (const C3dParameter* p = c.param("POINT", "DESCRIPTIONS")) c.descriptions = p->strings;
  if (const C3dParameter* p = c.param("POINT", "UNITS"); p && !p->strings.empty()) c.point_units = p->strings[0];
  {
    const std::string u = lower(c.point_units);
    c.metres_per_unit = u == "m" ? 1.0 : u == "cm" ? 0.01 : u == "in" ? 0.0254 : 0.001;
  }
  if (const C3dParameter* p = c.param("ANALOG", "LABELS")) c.analog_labels = p->strings;
  c.analog_labels.resize(size_t(c.analog_channels));
  if (const C3dParameter* p = c.param("ANALOG", "UNITS")) c.analog_units = p->strings;
  c.analog_units.resize(size_t(c.analog_channels));
  const int start = int(number_or(c, "POINT", "DATA_START", c.data_start));
  if (start < 1) fail_at_byte(source, 16, "expected a data start block >= 1, got " + std::to_string(start));

  // data
  const size_t word = c.float_data ? 4 : 2;
  const size_t frame_bytes = (size_t(c.points) * 4 + size_t(c.analog_channels) * c.analog_samples) * word;
  const size_t doff = size_t(start - 1) * 512;
  c.frames_in_file = c.frames;
  if (frame_bytes > 0 && (doff > bytes.size() || (bytes.size() - doff) / frame_bytes < size_t(c.frames))) {
    const size_t present = doff > bytes.size() ? 0 : (bytes.size() - doff) / frame_bytes;
    const std::string what = "point and analog data for " + std::to_string(c.frames) + " frames (" +
                             std::to_string(frame_bytes * size_t(c.frames)) + " bytes from byte " + std::to_string(doff) +
                             "), got " + std::to_string(present) + " complete frames";
    if (!allow_truncated) fail_at_byte(source, bytes.size(), "expected " + what + " (truncated file?)");
    c.warning = source + ": truncated: " + what + "; reading those";
    c.frames_in_file = int(present);
  }
  const double scale = std::abs(c.point_scale);
  const double mpu = c.metres_per_unit;
  const size_t P = size_t(c.points), A = size_t(c.analog_channels), S = size_t(c.analog_samples);
  c.point_data.resize(size_t(c.frames_in_file) * P);
  c.residual.resize(size_t(c.frames_in_file) * P);
  c.camera_mask.resize(size_t(c.frames_in_file) * P);
  c.analog.resize(size_t(c.frames_in_file) * S * A);
  std::vector<double> aoff(A, 0), ascale(A, 1);
  double gen = number_or(c, "ANALOG", "GEN_SCALE", 1);
  bool unsigned_analog = false;
  if (const C3dParameter* p = c.param("ANALOG", "FORMAT"); p && !p->strings.empty()) unsigned_analog = upper(p->strings[0]) == "UNSIGNED";
  if (const C3dParameter* p = c.param("ANALOG", "OFFSET"))
    for (size_t a = 0; a < A && a < p->numbers.size(); ++a) aoff[a] = p->numbers[a];
  if (const C3dParameter* p = c.param("ANALOG", "SCALE"))
    for (size_t a = 0; a < A && a < p->numbers.size(); ++a) ascale[a] = p->numbers[a];
  const Processor proc = c.processor;
  const uint8_t* base = r.data + doff;
  for (int t = 0; t < c.frames_in_file; ++t) {
    const uint8_t* f = base + size_t(t) * frame_bytes;
    for (size_t p = 0; p < P; ++p) {
      const uint8_t* q = f + p * 4 * word;
      double x, y, z, w;
      if (c.float_data) {
        x = load_f32(q, proc), y = load_f32(q + 4, proc), z = load_f32(q + 8, proc), w = load_f32(q + 12, proc);
      } else {
        x = load_i16(q, proc) * scale, y = load_i16(q + 2, proc) * scale, z = load_i16(q + 4, proc) * scale;
        w = load_i16(q + 6, proc);
      }
      const size_t i = size_t(t) * P + p;
      // the 4th word: high byte = cameras that saw the marker, low byte = residual / |scale|;
      // negative = invalid point
      const int word4 = std::isfinite(w) ? int(std::lround(std::max(-32768.0, std::min(32767.0, w)))) : -1;
      if (word4 < 0 || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
        c.point_data[i] = Eigen::Vector3d::Constant(NAN);
        c.residual[i] = -1;
        c.camera_mask[i] = 0;
      } else {
        c.point_data[i] = Eigen::Vector3d(x, y, z) * mpu;
        c.residual[i] = float((word4 & 0xff) * scale * mpu);
        c.camera_mask[i] = uint8_t((word4 >> 8) & 0x7f);
      }
    }
    const uint8_t* a0 = f + P * 4 * word;
    for (size_t s = 0; s < S; ++s)
      for (size_t a = 0; a < A; ++a) {
        const uint8_t* q = a0 + (s * A + a) * word;
        double raw;
        if (c.float_data) raw = load_f32(q, proc);
        else raw = unsigned_analog ? double(load_u16(q, proc)) : double(load_i16(q, proc));
        c.analog[(size_t(t) * S + s) * A + a] = (raw - aoff[a]) * ascale[a] * gen;
      }
  }
  return c;
}

MarkerTable c3d_markers(const C3dFile& c) {
  MarkerTable m;
  m.source = c.source;
  m.labels = c.labels;
  m.frames = c.frames_in_file;
  m.rate = c.point_rate;
  m.positions = c.point_data;
  m.source_units = c.point_units;
  m.up_axis = "z";
  if (const C3dParameter* p = c.param("POINT", "Y_SCREEN"); p && !p->strings.empty()) {
    const std::string s = lower(p->strings[0]);
    if (s.size() == 2) m.up_axis = std::string(1, s[1]);
  }
  // duplicate labels get a suffix so every keypoint name is unique
  for (size_t i = 0; i < m.labels.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (m.labels[j] == m.labels[i]) {
        m.labels[i] += "_" + std::to_string(i + 1);
        break;
      }
  return m;
}

}  // namespace stickbot::data

#include <cmath>
#include <cstring>
#include <map>

#include "data/atomic_file.h"
#include "data/c3d.h"
#include "data/error.h"

namespace stickbot::data {

namespace {

void put_i16(std::string& out, size_t at, int v, Processor p) {
  store_i16(reinterpret_cast<uint8_t*>(&out[at]), int16_t(uint16_t(v & 0xffff)), p);
}
void put_f32(std::string& out, size_t at, double v, Processor p) {
  store_f32(reinterpret_cast<uint8_t*>(&out[at]), float(v), p);
}

void set_number(std::vector<C3dParameter>& ps, const std::string& g, const std::string& n, int type, double v) {
  for (auto& p : ps)
    if (p.group == g && p.name == n) {
      p.type = type;
      p.dims.clear();
      p.numbers = {v};
      p.strings.clear();
      return;
    }
  C3dParameter p;
  p.group = g;
  p.name = n;
  p.type = type;
  p.numbers = {v};
  ps.push_back(p);
}

std::string encode_parameters(const std::vector<C3dParameter>& ps, Processor proc) {
  std::vector<std::string> groups;
  for (const auto& p : ps) {
    bool known = false;
    for (const auto& g : groups) known |= g == p.group;
    if (!known) groups.push_back(p.group);
  }
  std::string out;
  auto record = [&](const std::string& name, int id, const std::string& body) {
    if (name.empty() || name.size() > 127) fail("C3D writer: bad parameter name '" + name + "'");
    out += char(int8_t(name.size()));
    out += char(int8_t(id));
    out += name;
    const size_t link = out.size();
    out += std::string(2, '\0');
    out += body;
    put_i16(out, link, int(out.size() - link), proc);
  };
  for (size_t g = 0; g < groups.size(); ++g) record(groups[g], -int(g + 1), std::string(1, '\0'));
  for (const auto& p : ps) {
    int gid = 0;
    for (size_t g = 0; g < groups.size(); ++g)
      if (groups[g] == p.group) gid = int(g + 1);
    std::string body;
    body += char(int8_t(p.type));
    std::vector<int> dims = p.dims;
    std::string data;
    if (p.type == -1) {
      size_t len = 0;
      for (const auto& s : p.strings) len = std::max(len, s.size());
      if (p.strings.size() == 1 && dims.size() <= 1) dims = {int(len)};
      else dims = {int(len), int(p.strings.size())};
      for (const auto& s : p.strings) data += s + std::string(len - s.size(), ' ');
    } else {
      if (dims.empty() && p.numbers.size() != 1) dims = {int(p.numbers.size())};
      const size_t e = size_t(std::abs(p.type));
      data.assign(p.numbers.size() * e, '\0');
      for (size_t i = 0; i < p.numbers.size(); ++i) {
        if (p.type == 1) data[i] = char(uint8_t(int(p.numbers[i]) & 0xff));
        else if (p.type == 2) put_i16(data, i * 2, int(p.numbers[i]), proc);
        else put_f32(data, i * 4, p.numbers[i], proc);
      }
    }
    for (int d : dims)
      if (d < 0 || d > 255) fail("C3D writer: parameter " + p.group + ":" + p.name + " is too large for C3D");
    body += char(uint8_t(dims.size()));
    for (int d : dims) body += char(uint8_t(d));
    body += data;
    const std::string desc = p.description.substr(0, 255);
    body += char(uint8_t(desc.size()));
    body += desc;
    record(p.name, gid, body);
  }
  out += std::string(2, '\0');  // terminating empty record
  return out;
}

}  // namespace

std::string format_c3d(const C3dFile& c, Processor proc, bool float_data) {
  const size_t P = size_t(c.points), A = size_t(c.analog_channels), S = size_t(c.analog_samples);
  if (c.point_data.size() != size_t(c.frames_in_file) * P) fail("C3D writer: point data size does not match points x frames");
  if (c.analog.size() != size_t(c.frames_in_file) * S * A) fail("C3D writer: analog data size does not match");
  const double mpu = c.metres_per_unit;
  double scale = std::abs(c.point_scale);
  if (!float_data) {  // a scale that fits the largest coordinate in 16 bits
    double m = 0;
    for (const auto& p : c.point_data)
      if (p.allFinite()) m = std::max(m, p.cwiseAbs().maxCoeff() / mpu);
    scale = m > 0 ? m / 32000.0 : 1.0;
  }
  if (scale == 0) scale = 1;
  scale = double(float(scale));  // the reader sees the float32 scale: quantise with exactly that
  std::vector<C3dParameter> ps = c.parameters;
  set_number(ps, "POINT", "USED", 2, double(P));
  set_number(ps, "POINT", "FRAMES", 2, double(c.frames_in_file));
  set_number(ps, "POINT", "SCALE", 4, float_data ? -scale : scale);
  set_number(ps, "POINT", "RATE", 4, c.point_rate);
  if (A) {
    set_number(ps, "ANALOG", "USED", 2, double(A));
    set_number(ps, "ANALOG", "RATE", 4, c.analog_rate);
  }
  set_number(ps, "POINT", "DATA_START", 2, 0);  // patched below once the size is known
  std::string params = encode_parameters(ps, proc);
  const size_t nblocks = (params.size() + 4 + 511) / 512;
  const int data_start = int(2 + nblocks);
  set_number(ps, "POINT", "DATA_START", 2, data_start);
  params = encode_parameters(ps, proc);

  std::string out(512, '\0');
  out[0] = 2;
  out[1] = 0x50;
  put_i16(out, 2, int(P), proc);
  put_i16(out, 4, int(A * S), proc);
  const int first = c.first_frame > 0 ? c.first_frame : 1;
  put_i16(out, 6, first, proc);
  put_i16(out, 8, std::min(65535, first + c.frames_in_file - 1), proc);
  put_i16(out, 10, c.max_gap, proc);
  put_f32(out, 12, float_data ? -scale : scale, proc);
  put_i16(out, 16, data_start, proc);
  put_i16(out, 18, int(S), proc);
  put_f32(out, 20, c.point_rate, proc);
  std::string psec(nblocks * 512, '\0');
  psec[0] = 1;
  psec[1] = 0x50;
  psec[2] = char(uint8_t(nblocks));
  psec[3] = char(uint8_t(int(proc)));
  std::memcpy(&psec[4], params.data(), params.size());
  out += psec;

  std::vector<double> aoff(A, 0), ascale(A, 1);
  double gen = 1;
  if (const C3dParameter* p = c.param("ANALOG", "GEN_SCALE"); p && !p->numbers.empty()) gen = p->numbers[0];
  if (const C3dParameter* p = c.param("ANALOG", "OFFSET"))
    for (size_t a = 0; a < A && a < p->numbers.size(); ++a) aoff[a] = p->numbers[a];
  if (const C3dParameter* p = c.param("ANALOG", "SCALE"))
    for (size_t a = 0; a < A && a < p->numbers.size(); ++a) ascale[a] = p->numbers[a];
  const size_t word = float_data ? 4 : 2;
  const size_t frame_bytes = (P * 4 + A * S) * word;
  std::string data(size_t(c.frames_in_file) * frame_bytes, '\0');
  for (int t = 0; t < c.frames_in_file; ++t) {
    size_t at = size_t(t) * frame_bytes;
    for (size_t p = 0; p < P; ++p) {
      const size_t i = size_t(t) * P + p;
      const Eigen::Vector3d& v = c.point_data[i];
      const bool valid = v.allFinite() && c.residual[i] >= 0;
      int w = -1;
      if (valid) {
        const int res = int(std::lround(std::min(255.0, c.residual[i] / (scale * mpu))));
        w = (int(c.camera_mask[i]) << 8) | res;
      }
      for (int k = 0; k < 3; ++k) {
        const double x = valid ? v[k] / mpu : 0.0;
        if (float_data) put_f32(data, at + k * 4, x, proc);
        else put_i16(data, at + k * 2, int(std::lround(x / scale)), proc);
      }
      if (float_data) put_f32(data, at + 12, double(w), proc);
      else put_i16(data, at + 6, w, proc);
      at += 4 * word;
    }
    for (size_t s = 0; s < S; ++s)
      for (size_t a = 0; a < A; ++a) {
        const double k = ascale[a] * gen;
        const double raw = (k != 0 ? c.analog[(size_t(t) * S + s) * A + a] / k : 0.0) + aoff[a];
        if (float_data) put_f32(data, at, raw, proc);
        else put_i16(data, at, int(std::lround(std::max(-32768.0, std::min(65535.0, raw)))), proc);
        at += word;
      }
  }
  out += data;
  out.resize((out.size() + 511) / 512 * 512, '\0');
  return out;
}

void write_c3d(const std::string& path, const C3dFile& c, Processor proc, bool float_data) {
  write_file_atomic(path, format_c3d(c, proc, float_data));
}

}  // namespace stickbot::data

#include "data/binary.h"

#include <cmath>
#include <cstring>

#include "data/error.h"

namespace stickbot::data {

const char* processor_name(Processor p) {
  switch (p) {
    case Processor::Intel: return "intel";
    case Processor::Dec: return "dec";
    case Processor::Sgi: return "sgi";
  }
  return "?";
}

uint16_t load_u16(const uint8_t* p, Processor proc) {
  return proc == Processor::Sgi ? uint16_t(p[0] << 8 | p[1]) : uint16_t(p[1] << 8 | p[0]);
}

int16_t load_i16(const uint8_t* p, Processor proc) { return int16_t(load_u16(p, proc)); }

float load_f32(const uint8_t* p, Processor proc) {
  uint32_t bits;
  if (proc == Processor::Intel) {
    bits = uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
  } else if (proc == Processor::Sgi) {
    bits = uint32_t(p[3]) | uint32_t(p[2]) << 8 | uint32_t(p[1]) << 16 | uint32_t(p[0]) << 24;
  } else {
    // VAX F_floating: the first 16-bit word (little-endian) holds sign, exponent, high fraction.
    bits = uint32_t(p[2]) | uint32_t(p[3]) << 8 | uint32_t(p[0]) << 16 | uint32_t(p[1]) << 24;
    const uint32_t exponent = (bits >> 23) & 0xff;
    if (exponent == 0) return (bits >> 31) ? NAN : 0.0f;  // reserved operand / zero
    // 0.1f x 2^(e-128) = 1.f x 2^(e-129)
    const double mant = 1.0 + double(bits & 0x7fffff) / double(1 << 23);
    const double v = std::ldexp(mant, int(exponent) - 129);
    return float((bits >> 31) ? -v : v);
  }
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

void store_i16(uint8_t* p, int16_t v, Processor proc) {
  const uint16_t u = uint16_t(v);
  if (proc == Processor::Sgi) {
    p[0] = uint8_t(u >> 8);
    p[1] = uint8_t(u);
  } else {
    p[0] = uint8_t(u);
    p[1] = uint8_t(u >> 8);
  }
}

void store_f32(uint8_t* p, float v, Processor proc) {
  uint32_t bits;
  if (proc == Processor::Dec) {
    if (v == 0 || std::fpclassify(v) == FP_SUBNORMAL) {
      std::memset(p, 0, 4);
      return;
    }
    if (!std::isfinite(v)) fail("C3D writer: DEC floats cannot hold NaN or infinity");
    const float scaled = std::ldexp(v, 2);
    if (!std::isfinite(scaled)) fail("C3D writer: value out of the DEC float range");
    std::memcpy(&bits, &scaled, 4);
    p[2] = uint8_t(bits);
    p[3] = uint8_t(bits >> 8);
    p[0] = uint8_t(bits >> 16);
    p[1] = uint8_t(bits >> 24);
    return;
  }
  std::memcpy(&bits, &v, 4);
  if (proc == Processor::Sgi) {
    p[0] = uint8_t(bits >> 24);
    p[1] = uint8_t(bits >> 16);
    p[2] = uint8_t(bits >> 8);
    p[3] = uint8_t(bits);
  } else {
    p[0] = uint8_t(bits);
    p[1] = uint8_t(bits >> 8);
    p[2] = uint8_t(bits >> 16);
    p[3] = uint8_t(bits >> 24);
  }
}

}  // namespace stickbot::data

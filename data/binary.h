// data/binary.h — byte order and float formats of C3D's three processor types.
//
// Contract
//   Intel: little-endian integers, IEEE-754 floats. DEC (VAX): little-endian integers, VAX
//   F_floating floats (16-bit words swapped, exponent bias 128 + hidden 0.1 mantissa, i.e. IEEE
//   value * 4 with the words swapped). SGI/MIPS: big-endian integers and IEEE floats.
//   Decoding never fails; a VAX "reserved operand" (sign set, exponent 0) decodes to NaN and a
//   VAX zero to 0. Encoding a value outside the VAX range throws DataError.
#pragma once

#include <cstdint>

namespace stickbot::data {

enum class Processor { Intel = 84, Dec = 85, Sgi = 86 };

const char* processor_name(Processor p);

int16_t load_i16(const uint8_t* p, Processor proc);
uint16_t load_u16(const uint8_t* p, Processor proc);
float load_f32(const uint8_t* p, Processor proc);
void store_i16(uint8_t* p, int16_t v, Processor proc);
void store_f32(uint8_t* p, float v, Processor proc);

}  // namespace stickbot::data

#pragma once
// The Gleanmer reduced float format (docs/architecture.md "Golden model"): 19 bits = 1 sign, 8
// exponent (bias 127, as float32), 10 mantissa bits. A float19 value is the float32 value with the
// 13 low mantissa bits rounded away, round to nearest, ties to even. Subnormals round the same way;
// values that round past the largest finite float19 become infinity; NaN stays NaN (quiet).
//
// Bit pattern: bit 18 sign, bits 17..10 exponent, bits 9..0 mantissa, i.e. float32 bits >> 13.

#include <bit>
#include <cstdint>

#include "gleanmer/gmmap/params.h"

namespace gleanmer::gmmap {

inline constexpr int kFloat19Bits = 19;
inline constexpr std::uint32_t kFloat19Mask = (1u << kFloat19Bits) - 1u;

// float32 -> 19-bit pattern (in the low 19 bits), round to nearest even.
constexpr std::uint32_t encodeFloat19(float f) {
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(f);
  if ((bits & 0x7f800000u) == 0x7f800000u && (bits & 0x007fffffu) != 0u) {
    // NaN: keep sign, force a quiet NaN that survives the truncation.
    return ((bits >> 13) | 0x200u) & kFloat19Mask;
  }
  const std::uint32_t lsb = (bits >> 13) & 1u;
  const std::uint32_t rounded = bits + 0x0fffu + lsb;  // carries into the exponent as needed
  return (rounded >> 13) & kFloat19Mask;
}

constexpr float decodeFloat19(std::uint32_t pattern) {
  return std::bit_cast<float>((pattern & kFloat19Mask) << 13);
}

// The float32 value a float19 store/load round trip gives.
constexpr float roundToFloat19(float f) {
  return decodeFloat19(encodeFloat19(f));
}

// Quantise one stored value to the number format.
constexpr float quantize(float f, NumberFormat fmt) {
  return fmt == NumberFormat::kFloat19 ? roundToFloat19(f) : f;
}

}  // namespace gleanmer::gmmap

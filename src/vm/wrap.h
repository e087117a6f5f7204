// Two's-complement arithmetic at a register width of 1..16 bits (private to vm).
#pragma once

#include <cstdint>

namespace sigel::vm {

// x mod 2^bits, mapped to [-2^(bits-1), 2^(bits-1)); C++20 defines both the conversion and the
// arithmetic right shift used here
inline std::int32_t Wrap(std::int32_t x, int bits) {
  const int shift = 32 - bits;
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(x) << shift) >> shift;
}

inline std::int32_t RegisterMin(int bits) { return -(std::int32_t{1} << (bits - 1)); }
inline std::int32_t RegisterMax(int bits) { return (std::int32_t{1} << (bits - 1)) - 1; }

}  // namespace sigel::vm

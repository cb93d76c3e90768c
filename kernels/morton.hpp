#pragma once
// Morton (Z-order) codes: interleave the bits of three cell coordinates so that cells
// close in space are close in the code. Used to order cells and particles for locality.
#include <cstdint>

namespace wetbed::kernels {

// Spread the low 21 bits of v so that bit k moves to bit 3k.
constexpr std::uint64_t spread_bits_3d(std::uint64_t v) {
  v &= 0x1fffffULL;
  v = (v | (v << 32)) & 0x1f00000000ffffULL;
  v = (v | (v << 16)) & 0x1f0000ff0000ffULL;
  v = (v | (v << 8)) & 0x100f00f00f00f00fULL;
  v = (v | (v << 4)) & 0x10c30c30c30c30c3ULL;
  v = (v | (v << 2)) & 0x1249249249249249ULL;
  return v;
}

constexpr std::uint64_t morton_code(std::uint32_t ix, std::uint32_t iy, std::uint32_t iz) {
  return spread_bits_3d(ix) | (spread_bits_3d(iy) << 1) | (spread_bits_3d(iz) << 2);
}

}  // namespace wetbed::kernels

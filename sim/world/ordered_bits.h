#pragma once
// A float's bits as an int that orders as the float does (for all but NaN;
// -0 below +0), and back. A min or max over these ints vectorises where one
// over floats does not: without -ffast-math a float min's result depends on
// the order of the operands when one is NaN.

#include <bit>
#include <cstdint>

namespace trisense::sim {

inline std::int32_t OrderedBits(float f) {
  const auto b = std::bit_cast<std::int32_t>(f);
  return b ^ ((b >> 31) & 0x7FFFFFFF);
}

inline float FromOrderedBits(std::int32_t k) {
  return std::bit_cast<float>(k ^ ((k >> 31) & 0x7FFFFFFF));
}

}  // namespace trisense::sim

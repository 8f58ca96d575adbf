#include "sim/world/point_bounds.h"

#include <algorithm>
#include <bit>
#include <cstdint>

namespace trisense::sim {

namespace {

// A float's bits as an int that orders as the float does (for all but NaN;
// -0 below +0), and back. A min or max over these ints vectorises where one
// over floats does not: without -ffast-math a float min's result depends on
// the order of the operands when one is NaN.
inline std::int32_t OrderedBits(float f) {
  const auto b = std::bit_cast<std::int32_t>(f);
  return b ^ ((b >> 31) & 0x7FFFFFFF);
}

inline float FromOrderedBits(std::int32_t k) {
  return std::bit_cast<float>(k ^ ((k >> 31) & 0x7FFFFFFF));
}

}  // namespace

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) PointBounds BoundsOf(
    const float* __restrict x, const float* __restrict y, size_t n) {
  std::int32_t min_x = OrderedBits(x[0]), max_x = min_x;
  std::int32_t min_y = OrderedBits(y[0]), max_y = min_y;
  for (size_t k = 1; k < n; ++k) {
    const std::int32_t bx = OrderedBits(x[k]), by = OrderedBits(y[k]);
    min_x = std::min(min_x, bx);
    max_x = std::max(max_x, bx);
    min_y = std::min(min_y, by);
    max_y = std::max(max_y, by);
  }
  return {FromOrderedBits(min_x), FromOrderedBits(max_x), FromOrderedBits(min_y),
          FromOrderedBits(max_y)};
}

}  // namespace trisense::sim

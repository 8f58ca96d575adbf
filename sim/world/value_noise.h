#pragma once
// Value noise on a hashed lattice, for the procedural textures: cheap,
// deterministic from a key, and written so loops over it vectorise.

#include <cstdint>

namespace trisense::sim {

constexpr std::uint32_t kHashX = 0x8da6b343u;
constexpr std::uint32_t kHashY = 0xd8163841u;

// Value in [0, 1) of a lattice cell from its pre-multiplied coordinates
// (ix * kHashX, iy * kHashY): one multiply per cell, so the four corners of a
// cell cost four multiplies and the loop vectorises with 32-bit lanes.
inline float Lattice(std::uint32_t hx, std::uint32_t hy, std::uint32_t key) {
  std::uint32_t h = hx ^ hy ^ key;
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  return static_cast<float>(static_cast<std::int32_t>(h >> 8)) * (1.0f / 16777216.0f);
}

// Value noise in [0, 1] with smoothstep interpolation; `inv_cell` is 1/cell size.
inline float ValueNoise(float x, float y, float inv_cell, std::uint32_t key) {
  const float sx = x * inv_cell;
  const float sy = y * inv_cell;
  // Floor by truncation and correction (floorf does not vectorise without -ffast-math).
  std::int32_t ix = static_cast<std::int32_t>(sx);
  std::int32_t iy = static_cast<std::int32_t>(sy);
  ix -= sx < static_cast<float>(ix);
  iy -= sy < static_cast<float>(iy);
  float tx = sx - static_cast<float>(ix);
  float ty = sy - static_cast<float>(iy);
  tx = tx * tx * (3.0f - 2.0f * tx);
  ty = ty * ty * (3.0f - 2.0f * ty);
  const std::uint32_t hx0 = static_cast<std::uint32_t>(ix) * kHashX;
  const std::uint32_t hy0 = static_cast<std::uint32_t>(iy) * kHashY;
  const std::uint32_t hx1 = hx0 + kHashX;
  const std::uint32_t hy1 = hy0 + kHashY;
  const float v00 = Lattice(hx0, hy0, key);
  const float v10 = Lattice(hx1, hy0, key);
  const float v01 = Lattice(hx0, hy1, key);
  const float v11 = Lattice(hx1, hy1, key);
  const float a = v00 + (v10 - v00) * tx;
  const float b = v01 + (v11 - v01) * tx;
  return a + (b - a) * ty;
}

// The same noise at lattice coordinates (sx, sy) (a point already divided by
// the cells, which may differ along x and y).
inline float ValueNoise2(float sx, float sy, std::uint32_t key) {
  return ValueNoise(sx, sy, 1.0f, key);
}

}  // namespace trisense::sim

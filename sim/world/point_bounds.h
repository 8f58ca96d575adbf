#pragma once
// The bounds of a batch of points in the deck plane: the texture's detail
// stretches and the renderer's shadow stretches pick the features near them
// by these.

#include <cstddef>

namespace trisense::sim {

struct PointBounds {
  float min_x, max_x, min_y, max_y;
};

// The bounds of the n >= 1 points (x[k], y[k]), exactly (no NaN among them).
PointBounds BoundsOf(const float* x, const float* y, size_t n);

}  // namespace trisense::sim

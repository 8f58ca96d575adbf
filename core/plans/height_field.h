#pragma once
// The deck's surface in the plan frame, from the fused map's points: the
// median height of the points in each cell of a grid, holes filled from
// their neighbours, read between cells by bilinear interpolation. The plans
// project the camera images onto it.

#include <vector>

#include <Eigen/Core>

#include "core/plans/plan_frame.h"

namespace trisense::core {

class HeightField {
 public:
  // `points`: map points in P; cells of `cell_m` over `extent`.
  HeightField(const std::vector<Eigen::Vector3d>& points, const PlanExtent& extent, double cell_m);
  // The surface's z at (x, y) (P); the nearest filled cell's beyond the grid.
  double At(double x, double y) const;
  bool empty() const { return !any_; }

 private:
  PlanExtent extent_;
  double cell_ = 0.05;
  int nx_ = 0, ny_ = 0;
  std::vector<double> z_;
  bool any_ = false;
};

}  // namespace trisense::core

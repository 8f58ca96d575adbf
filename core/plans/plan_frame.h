#pragma once
// The plans' frame P, from the fused survey alone (no truth): its origin is
// the first posed GPR scan's origin, z the deck's normal (the mean of the
// GPR frames' up axes: the antenna rides on the deck), x the lanes'
// direction (the principal axis of the scans' positions across the deck's
// plane, turned so that the first pass runs towards +x), y = z x x. A plan
// pixel's (x, y) are metres in P; its rows run from +y (row 0) to -y.

#include <vector>

#include <Eigen/Core>

#include "core/fusion/fused_outputs.h"
#include "core/geometry/rigid3.h"

namespace trisense::core {

struct PlanFrame {
  Rigid3d plan_from_world;
  Rigid3d world_from_plan;
};

// Needs at least two posed scans apart.
Expected<PlanFrame> PlanFrameOf(const std::vector<FusedScan>& scans);

// The rectangle a plan covers, metres in P.
struct PlanExtent {
  double min_x = 0.0, max_x = 0.0, min_y = 0.0, max_y = 0.0;
  bool Contains(double x, double y) const {
    return x >= min_x && x <= max_x && y >= min_y && y <= max_y;
  }
};

}  // namespace trisense::core

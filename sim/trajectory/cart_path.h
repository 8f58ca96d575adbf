#pragma once
// The ground track of the GPR origin of a hand-pushed survey cart: straight
// passes joined by "light-bulb" U-turns (right, left, right arcs, so a pass
// can return next to the previous one), with a smooth random lateral wander on
// the straights. Sampled finely and looked up by true path length.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "sim/scenario/scenario.h"
#include "sim/surface/deck_surface.h"

namespace trisense::sim {

struct PathPoint {
  double s_m = 0.0;  // true path length from the start
  double x_m = 0.0;  // deck frame
  double y_m = 0.0;
  double heading_rad = 0.0;  // direction of travel, from +x towards +y
  double curvature_per_m = 0.0;
  int pass = 0;  // pass index; -1 in a U-turn
};

class CartPath {
 public:
  // On `surface` (optional): path lengths are then along the deck as it rises
  // and falls, which is what the wheel rolls.
  CartPath(const TrajectoryConfig& config, std::uint64_t seed,
           const DeckSurface* surface = nullptr);

  double length_m() const { return samples_.back().s_m; }
  // Interpolated point at true path length s (clamped to the path).
  PathPoint At(double s_m) const;
  const std::vector<PathPoint>& samples() const { return samples_; }
  // Path-length intervals [begin, end) of each straight pass.
  const std::vector<std::pair<double, double>>& pass_intervals() const { return pass_intervals_; }

 private:
  std::vector<PathPoint> samples_;
  std::vector<std::pair<double, double>> pass_intervals_;
};

}  // namespace trisense::sim

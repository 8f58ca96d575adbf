#include "sim/dataset/tssm_truth.h"

#include <algorithm>
#include <cmath>

namespace trisense::sim {

std::vector<TrueCrossing> FindCrossings(const World& world, const CartMotion& motion,
                                        const EncoderModel& encoder) {
  std::vector<TrueCrossing> out;
  const std::vector<PathPoint>& path = motion.path().samples();
  for (const Plate& plate : world.plates()) {
    const auto corners = plate.TopCorners();
    for (int side = 0; side < 4; ++side) {
      const Eigen::Vector2d a = corners[side].head<2>();
      const Eigen::Vector2d b = corners[(side + 1) % 4].head<2>();
      const Eigen::Vector2d d = b - a;
      const Eigen::Vector2d normal(-d.y(), d.x());
      // Signed distance of each path sample to the edge's line; a sign change
      // within the edge's extent is a crossing.
      for (size_t i = 1; i < path.size(); ++i) {
        const Eigen::Vector2d p0(path[i - 1].x_m, path[i - 1].y_m);
        const Eigen::Vector2d p1(path[i].x_m, path[i].y_m);
        const double f0 = normal.dot(p0 - a);
        const double f1 = normal.dot(p1 - a);
        if ((f0 < 0.0) == (f1 < 0.0) || f0 == f1) continue;
        const double alpha = f0 / (f0 - f1);
        const Eigen::Vector2d q = p0 + alpha * (p1 - p0);
        const double along = d.dot(q - a) / d.squaredNorm();
        if (along < 0.0 || along > 1.0) continue;
        TrueCrossing c;
        c.plate = plate.id;
        c.side = side;
        c.s_m = path[i - 1].s_m + alpha * (path[i].s_m - path[i - 1].s_m);
        c.pass = path[i].pass;
        c.t_s = motion.TimeAtPathLength(c.s_m);
        c.xyz_m = Eigen::Vector3d(q.x(), q.y(), world.surface().Height(q.x(), q.y()));
        c.l_m = encoder.Reading(c.s_m);
        // Corners run around the plate counter-clockwise, so the interior is on
        // the left of each edge: entering means going from right to left.
        c.entering = f0 < 0.0 && f1 >= 0.0;
        out.push_back(c);
      }
    }
  }
  std::sort(out.begin(), out.end(),
            [](const TrueCrossing& x, const TrueCrossing& y) { return x.s_m < y.s_m; });
  for (size_t i = 0; i < out.size(); ++i) out[i].p = static_cast<int>(i) + 1;
  // Each entering crossing and the next crossing of the same plate, which
  // leaves it, make one traversal.
  for (size_t i = 0; i < out.size(); ++i) {
    if (!out[i].entering) continue;
    for (size_t j = i + 1; j < out.size(); ++j) {
      if (out[j].plate != out[i].plate) continue;
      if (!out[j].entering) out[i].traversal_m = out[j].traversal_m = out[j].s_m - out[i].s_m;
      break;
    }
  }
  return out;
}

std::optional<CrossingSpan> FirstPassSpan(const std::vector<TrueCrossing>& crossings) {
  CrossingSpan span;
  for (const TrueCrossing& c : crossings) {
    if (c.pass != 0 || c.traversal_m < kMinSpanTraversalM) continue;
    if (!span.first) span.first = &c;
    span.last = &c;
  }
  if (!span.first || span.first == span.last) return std::nullopt;
  return span;
}

}  // namespace trisense::sim

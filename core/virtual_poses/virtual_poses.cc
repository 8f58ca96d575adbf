#include "core/virtual_poses/virtual_poses.h"

#include <algorithm>
#include <cmath>

#include "core/stats/order_statistics.h"

namespace trisense::core {

std::optional<SkewLineClosest> ClosestOnSegmentLine(const Eigen::Vector3d& p1,
                                                    const Eigen::Vector3d& d1,
                                                    const Eigen::Vector3d& p2,
                                                    const Eigen::Vector3d& d2) {
  const Eigen::Vector3d n1 = d1.cross(d1.cross(d2));
  const double denom = d2.dot(n1);
  if (std::abs(denom) < 1e-15 * d1.squaredNorm() * d2.squaredNorm()) return std::nullopt;
  SkewLineClosest out;
  out.s = (p1 - p2).dot(n1) / denom;
  out.point = p2 + out.s * d2;
  return out;
}

double MetresPerUnitFromHeight(const CameraTrack& track, const Rigid3d& cam_from_gpr,
                               const std::vector<DeckPlane>& frame_deck) {
  std::vector<double> ratios;
  for (size_t i = 0; i < track.cam_from_world.size(); ++i) {
    const Rigid3d& pose = track.cam_from_world[i];
    const size_t k = static_cast<size_t>(track.frame[i]);
    if (k >= frame_deck.size()) continue;
    const DeckPlane& deck = frame_deck[k];
    const double height_units = deck.normal.dot(pose.Inverse().translation) - deck.offset;
    const double height_m = -(pose.rotation * deck.normal).dot(cam_from_gpr.translation);
    if (height_units > 0 && height_m > 0) ratios.push_back(height_m / height_units);
  }
  if (ratios.empty()) return 1.0;
  return Median(ratios);
}

// How far outside its segment (as a fraction of it) a crossing's closest
// point may fall and still be taken, at the segment's end.
constexpr double kSegmentSlack = 0.05;

std::vector<Crossing> FindCrossings(const PlateMap& plates, const CameraTrack& track,
                                    const Rigid3d& cam_from_gpr, double metres_per_unit) {
  std::vector<Crossing> out;
  const std::vector<Eigen::Vector3d> g = GprTrack(track, cam_from_gpr, metres_per_unit);
  for (const PlateEdges& plate : plates.plates) {
    for (int side = 0; side < 4; ++side) {
      const EdgeLine& edge = plate.edges[side];
      if (!edge.valid) continue;
      // The plate's inside is to the left of the edge, seen from above.
      const Eigen::Vector3d inward = plate.top_normal.cross(edge.direction);
      const double margin = 0.02 * (edge.t_end - edge.t_begin);
      for (size_t k = 0; k + 1 < g.size(); ++k) {
        const Eigen::Vector3d d2 = g[k + 1] - g[k];
        // A quick side test before eq. (1): the two origins on either side of the edge.
        const double a = inward.dot(g[k] - edge.point), b = inward.dot(g[k + 1] - edge.point);
        if ((a < 0) == (b < 0)) continue;
        std::optional<SkewLineClosest> c =
            ClosestOnSegmentLine(edge.point, edge.direction, g[k], d2);
        // The side test puts the crossing on this segment; the closest point
        // of the two 3D lines may fall a hair outside it, as when the
        // crossing is at a frame's own moment.
        if (!c || c->s < -kSegmentSlack || c->s > 1.0 + kSegmentSlack) continue;
        if (c->s < 0.0 || c->s > 1.0) {
          c->s = std::clamp(c->s, 0.0, 1.0);
          c->point = g[k] + c->s * d2;
        }
        const double t = edge.direction.dot(c->point - edge.point);
        if (t < edge.t_begin - margin || t > edge.t_end + margin) continue;
        Crossing x;
        x.plate = plate.id;
        x.side = side;
        x.k = static_cast<int>(k);
        x.fraction = c->s;
        x.entering = a < 0;
        x.t_s = track.t_s[k] + c->s * (track.t_s[k + 1] - track.t_s[k]);
        x.gpr = c->point;
        x.cam_from_world = Interpolate(track.cam_from_world[k], track.cam_from_world[k + 1], c->s);
        out.push_back(x);
      }
    }
  }
  std::sort(out.begin(), out.end(), [](const Crossing& x, const Crossing& y) {
    return x.k + x.fraction < y.k + y.fraction;
  });
  return out;
}

}  // namespace trisense::core

#include "core/fusion_types/fusion_types.h"

namespace trisense::core {

Eigen::Vector3d GprOrigin(const Rigid3d& cam_from_world, const Rigid3d& cam_from_gpr,
                          double metres_per_unit) {
  // x_w = (cam_from_world)^-1 * (cam_from_gpr * 0), the offset rescaled into map units.
  return cam_from_world.rotation.conjugate() *
         (cam_from_gpr.translation / metres_per_unit - cam_from_world.translation);
}

std::vector<Eigen::Vector3d> GprTrack(const CameraTrack& track, const Rigid3d& cam_from_gpr,
                                      double metres_per_unit) {
  std::vector<Eigen::Vector3d> g;
  g.reserve(track.cam_from_world.size());
  for (const Rigid3d& pose : track.cam_from_world)
    g.push_back(GprOrigin(pose, cam_from_gpr, metres_per_unit));
  return g;
}

double TrackLength(const std::vector<Eigen::Vector3d>& g, int k_a, double fraction_a, int k_b,
                   double fraction_b) {
  if (k_b + fraction_b < k_a + fraction_a) return -TrackLength(g, k_b, fraction_b, k_a, fraction_a);
  const auto at = [&](int k, double fraction) {
    return k + 1 < static_cast<int>(g.size())
               ? Eigen::Vector3d((1 - fraction) * g[k] + fraction * g[k + 1])
               : g[k];
  };
  if (k_a == k_b) return (at(k_b, fraction_b) - at(k_a, fraction_a)).norm();
  double length = (g[k_a + 1] - at(k_a, fraction_a)).norm();
  for (int k = k_a + 1; k < k_b; ++k) length += (g[k + 1] - g[k]).norm();
  return length + (at(k_b, fraction_b) - g[k_b]).norm();
}

}  // namespace trisense::core

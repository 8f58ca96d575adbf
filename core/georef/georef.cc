#include "core/georef/georef.h"

#include <algorithm>

namespace trisense::core {

std::vector<GeorefScan> Georeference(int scans, double spm, const CameraTrack& track,
                                     const FrameSync& sync, const Rigid3d& cam_from_gpr) {
  std::vector<GeorefScan> out;
  if (track.cam_from_world.empty() || sync.scan.size() != track.cam_from_world.size()) return out;
  // The frames' scans, made non-decreasing (a standing cart may step back by rounding).
  std::vector<double> scan = sync.scan;
  for (size_t k = 1; k < scan.size(); ++k) scan[k] = std::max(scan[k], scan[k - 1]);
  const size_t n = scan.size();
  out.reserve(scans);
  for (int j = 0; j < scans; ++j) {
    GeorefScan s;
    s.j = j;
    s.l_m = j / spm;
    Rigid3d cam_from_world;
    if (j <= scan.front()) {
      cam_from_world = track.cam_from_world.front();
      s.posed = j >= scan.front();
    } else if (j >= scan.back()) {
      cam_from_world = track.cam_from_world.back();
      s.posed = j <= scan.back();
    } else {
      const size_t k =
          static_cast<size_t>(std::upper_bound(scan.begin(), scan.end(), static_cast<double>(j)) -
                              scan.begin()) -
          1;
      const size_t k1 = std::min(k + 1, n - 1);
      const double span = scan[k1] - scan[k];
      const double a = span > 0 ? (j - scan[k]) / span : 0.0;
      cam_from_world = Interpolate(track.cam_from_world[k], track.cam_from_world[k1], a);
      s.posed = a == 0.0 || track.frame[k1] - track.frame[k] <= 1;
    }
    s.world_from_gpr = cam_from_world.Inverse() * cam_from_gpr;
    out.push_back(s);
  }
  return out;
}

}  // namespace trisense::core

#include "core/sync/sync.h"

namespace trisense::core {

FrameSync SyncFrames(const std::vector<Tssm>& tssms, const std::vector<Eigen::Vector3d>& g,
                     double scans_per_m, double kappa) {
  FrameSync out;
  if (tssms.empty() || g.empty()) return out;
  const Tssm& first = tssms.front();
  out.l_m.resize(g.size());
  out.scan.resize(g.size());
  for (size_t k = 0; k < g.size(); ++k) {
    // Signed: frames before the first virtual pose get readings below l_0.
    out.l_m[k] = first.l_m + kappa * TrackLength(g, first.crossing.k, first.crossing.fraction,
                                                 static_cast<int>(k), 0.0);
    out.scan[k] = out.l_m[k] * scans_per_m;
  }
  return out;
}

}  // namespace trisense::core

#include "core/scale/local_scale.h"

#include <cmath>

namespace trisense::core {

namespace {

std::vector<const Tssm*> LeadingEdges(const std::vector<Tssm>& tssms) {
  std::vector<const Tssm*> out;
  for (const Tssm& t : tssms) {
    if (t.crossing.entering) out.push_back(&t);
  }
  return out;
}

LocalScales FromBreaks(const std::vector<const Tssm*>& edges,
                       const std::vector<Eigen::Vector3d>& g) {
  LocalScales out;
  if (edges.size() < 2) return out;
  out.per_track.assign(g.size(), 0.0);
  for (size_t i = 0; i + 1 < edges.size(); ++i) {
    const Tssm& a = *edges[i];
    const Tssm& b = *edges[i + 1];
    const double units =
        TrackLength(g, a.crossing.k, a.crossing.fraction, b.crossing.k, b.crossing.fraction);
    if (units <= 0) continue;
    const double s = (b.l_m - a.l_m) / units;
    out.segments.push_back({a.p, b.p, s});
    // Steps from track index k to k + 1 belong to index k + 1.
    for (int k = a.crossing.k + 1; k <= b.crossing.k && k < static_cast<int>(g.size()); ++k)
      out.per_track[k] = s;
  }
  if (out.segments.empty()) {
    out.per_track.clear();
    return out;
  }
  // Before the first and after the last leading edge: the nearest scale.
  const int first = edges.front()->crossing.k, last = edges.back()->crossing.k;
  for (int k = 0; k <= first && k < static_cast<int>(g.size()); ++k)
    out.per_track[k] = out.segments.front().scale;
  for (int k = last + 1; k < static_cast<int>(g.size()); ++k)
    out.per_track[k] = out.segments.back().scale;
  // Any step left between unusable segments takes the previous one's.
  for (size_t k = 1; k < g.size(); ++k) {
    if (out.per_track[k] == 0.0) out.per_track[k] = out.per_track[k - 1];
  }
  return out;
}

}  // namespace

LocalScales EstimateLocalScales(const std::vector<Tssm>& tssms,
                                const std::vector<Eigen::Vector3d>& g) {
  return FromBreaks(LeadingEdges(tssms), g);
}

LocalScales EstimateGlobalScale(const std::vector<Tssm>& tssms,
                                const std::vector<Eigen::Vector3d>& g) {
  const std::vector<const Tssm*> edges = LeadingEdges(tssms);
  if (edges.size() < 2) return {};
  return FromBreaks({edges.front(), edges.back()}, g);
}

void ApplyScales(const LocalScales& scales, CameraTrack& track,
                 std::vector<Eigen::Vector3d>& points, const std::vector<int>& anchor) {
  if (scales.per_track.size() != track.cam_from_world.size()) return;
  const size_t n = track.cam_from_world.size();
  std::vector<Eigen::Vector3d> old_centre(n), new_centre(n);
  for (size_t k = 0; k < n; ++k) old_centre[k] = track.cam_from_world[k].Inverse().translation;
  new_centre[0] = scales.per_track[0] * old_centre[0];
  for (size_t k = 1; k < n; ++k)
    new_centre[k] = new_centre[k - 1] + scales.per_track[k] * (old_centre[k] - old_centre[k - 1]);
  for (size_t k = 0; k < n; ++k) {
    Rigid3d& pose = track.cam_from_world[k];
    pose.translation = -(pose.rotation * new_centre[k]);
  }
  for (size_t i = 0; i < points.size(); ++i) {
    const int a = i < anchor.size() ? anchor[i] : -1;
    if (a < 0 || !points[i].allFinite()) continue;
    points[i] = new_centre[a] + scales.per_track[a] * (points[i] - old_centre[a]);
  }
}

}  // namespace trisense::core

#include "core/vo/local_mapping.h"

#include <algorithm>
#include <cmath>

#include "core/geometry/triangulation.h"
#include "core/stats/order_statistics.h"
#include "core/vo/projection_matching.h"
#include "core/vo/reprojection_error.h"

namespace trisense::core {

double MedianDepth(const Map& map, int kf) {
  const Keyframe& k = map.keyframes()[kf];
  std::vector<double> depths;
  for (int id : k.point_of) {
    if (id >= 0 && !map.points()[id].bad)
      depths.push_back(DepthIn(k.cam_from_world, map.points()[id].xyz));
  }
  if (depths.empty()) return 1.0;
  return Median(depths);
}

int TriangulateNewPoints(Map& map, int kf, const std::vector<int>& neighbours,
                         const CameraModel& camera, const LocalMappingOptions& o) {
  int made = 0;
  const double depth = MedianDepth(map, kf);
  const double slack_px = o.search_slack_px * std::max(1.0, camera.PixelScale());
  const double min_parallax = o.min_parallax_deg * M_PI / 180.0;
  for (int nb : neighbours) {
    const Keyframe& a = map.keyframes()[kf];
    const Keyframe& b = map.keyframes()[nb];
    const Rigid3d b_from_a = b.cam_from_world * a.cam_from_world.Inverse();
    if (b_from_a.translation.norm() < o.min_baseline * depth) continue;  // no baseline
    // Fundamental matrix in normalised coordinates: x_b^T E x_a = 0.
    const Eigen::Vector3d& t = b_from_a.translation;
    Eigen::Matrix3d tx;
    tx << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
    const Eigen::Matrix3d e = tx * b_from_a.RotationMatrix();
    std::vector<char> b_used(b.features.size(), 0);
    for (size_t i = 0; i < b.features.size(); ++i) b_used[i] = b.point_of[i] >= 0;
    for (size_t i = 0; i < a.features.size(); ++i) {
      if (map.keyframes()[kf].point_of[i] >= 0) continue;
      const Eigen::Vector2d& na = a.features.normalized[i];
      const Eigen::Vector3d ray(na.x(), na.y(), 1.0);
      // The segment of plausible depths, projected into b.
      const std::optional<Eigen::Vector2d> p0 =
          camera.Project(b_from_a * (o.near_depth * depth * ray));
      const std::optional<Eigen::Vector2d> p1 =
          camera.Project(b_from_a * (o.far_depth * depth * ray));
      if (!p0 || !p1) continue;
      const Eigen::Vector2d mid = 0.5 * (*p0 + *p1);
      const double radius = 0.5 * (*p1 - *p0).norm() + slack_px;
      const int level = a.features.keypoints[i].octave;
      const Eigen::Vector3d line = e * ray;  // epipolar line in b's normalised plane
      const double line_norm = std::hypot(line.x(), line.y());
      NearestTwo nearest;
      b.features.ForEachInRadius(mid, radius, level - 1, level + 1, [&](int j) {
        if (b_used[j]) return;
        const Eigen::Vector2d& nb2 = b.features.normalized[j];
        const double dist_px =
            std::abs(line.dot(Eigen::Vector3d(nb2.x(), nb2.y(), 1.0))) / line_norm * camera.fx;
        if (dist_px > o.epipolar_sigmas * b.features.SigmaPx(j)) return;
        nearest.Offer(DescriptorDistance(a.features.Descriptor(i), b.features.Descriptor(j)), j);
      });
      if (!nearest.Accept(o.max_distance, o.ratio)) continue;
      const int best_j = nearest.index;
      const std::vector<ViewRay> views = {{a.cam_from_world, na},
                                          {b.cam_from_world, b.features.normalized[best_j]}};
      const std::optional<Eigen::Vector3d> x = TriangulateDlt(views);
      if (!x || DepthIn(a.cam_from_world, *x) <= 0 || DepthIn(b.cam_from_world, *x) <= 0) continue;
      if (MaxParallaxRad(views, *x) < min_parallax) continue;
      bool consistent = true;
      for (size_t v = 0; v < views.size(); ++v) {
        const Eigen::Vector3d c = views[v].cam_from_world * *x;
        const double sigma = v == 0 ? a.features.SigmaPx(i) : b.features.SigmaPx(best_j);
        consistent = consistent && ReprojectionChi2(c, views[v].normalized, camera.fx, camera.fy,
                                                    sigma) < kChi2Of2Dof95;
      }
      if (!consistent) continue;
      map.AddPoint(*x, {{nb, best_j}, {kf, static_cast<int>(i)}});
      b_used[best_j] = 1;
      ++made;
    }
  }
  return made;
}

int FusePoints(Map& map, int kf, const std::vector<int>& point_ids, const CameraModel& camera,
               const ProjectionSearchOptions& o) {
  std::vector<int> candidates;
  for (int id : point_ids) {
    const MapPoint& p = map.points()[id];
    if (p.bad) continue;
    bool seen = false;
    for (const Observation& ob : p.observations) seen = seen || ob.keyframe == kf;
    if (!seen) candidates.push_back(id);
  }
  const std::vector<ProjectedMatch> matches = SearchByProjection(
      map, candidates, map.keyframes()[kf].features, map.keyframes()[kf].cam_from_world, camera, o);
  int fused = 0;
  for (const ProjectedMatch& m : matches) {
    MapPoint& p = map.points()[m.point];
    if (p.bad) continue;
    // The reprojection must also pass the chi-square test at the keypoint.
    const Keyframe& k = map.keyframes()[kf];
    const Eigen::Vector3d c = k.cam_from_world * p.xyz;
    const Eigen::Vector2d& n = k.features.normalized[m.keypoint];
    if (ReprojectionChi2(c, n, camera.fx, camera.fy, k.features.SigmaPx(m.keypoint)) >
        kChi2Of2Dof95)
      continue;
    const int existing = k.point_of[m.keypoint];
    if (existing < 0) {
      map.AddObservation(m.point, kf, m.keypoint);
    } else if (existing != m.point) {
      const MapPoint& q = map.points()[existing];
      if (q.observations.size() >= p.observations.size()) {
        map.Merge(m.point, existing);
      } else {
        map.Merge(existing, m.point);
      }
    }
    ++fused;
  }
  return fused;
}

int CullPoints(Map& map, int current_kf, const LocalMappingOptions& o) {
  int culled = 0;
  for (MapPoint& p : map.points()) {
    if (p.bad || current_kf - p.first_keyframe < 2) continue;
    const bool weak_track =
        p.visible >= o.cull_min_visible && p.found < o.cull_min_found * p.visible;
    const bool few_views = current_kf - p.first_keyframe >= 3 && p.observations.size() < 3;
    if (weak_track || few_views) {
      map.MarkBad(p.id);
      ++culled;
    }
  }
  return culled;
}

}  // namespace trisense::core

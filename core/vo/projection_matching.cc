#include "core/vo/projection_matching.h"

#include <algorithm>
#include <cmath>

namespace trisense::core {

std::vector<ProjectedMatch> SearchByProjection(const Map& map, const std::vector<int>& point_ids,
                                               const Features& features,
                                               const Rigid3d& cam_from_world,
                                               const CameraModel& camera,
                                               const ProjectionSearchOptions& o,
                                               std::vector<int>* visible) {
  std::vector<int> best_point(features.size(), -1);
  std::vector<int> best_dist(features.size(), 256);
  const Eigen::Matrix3d r = cam_from_world.RotationMatrix();
  const double radius_px = o.radius_px * std::max(1.0, camera.PixelScale());
  for (int id : point_ids) {
    const MapPoint& p = map.points()[id];
    if (p.bad) continue;
    const Eigen::Vector3d c = r * p.xyz + cam_from_world.translation;
    if (c.z() <= 1e-6) continue;
    const std::optional<Eigen::Vector2d> px = camera.Project(c);
    if (!px || !camera.InImage(*px, 2.0)) continue;
    if (visible) visible->push_back(id);
    const Keyframe& ref = map.keyframes()[p.descriptor_kf];
    const int level = ref.features.keypoints[p.descriptor_kp].octave;
    const double radius = radius_px * std::pow(features.scale_factor, level);
    const std::uint8_t* desc = map.Descriptor(id);
    NearestTwo nearest;
    features.ForEachInRadius(*px, radius, level - 1, level + 1, [&](int kp) {
      if (!o.skip_keypoints || !(*o.skip_keypoints)[kp])
        nearest.Offer(DescriptorDistance(desc, features.Descriptor(kp)), kp);
    });
    if (!nearest.Accept(o.max_distance, o.ratio)) continue;
    if (nearest.best < best_dist[nearest.index]) {
      best_dist[nearest.index] = nearest.best;
      best_point[nearest.index] = id;
    }
  }
  std::vector<ProjectedMatch> out;
  for (size_t kp = 0; kp < features.size(); ++kp) {
    if (best_point[kp] >= 0) out.push_back({best_point[kp], static_cast<int>(kp), best_dist[kp]});
  }
  return out;
}

}  // namespace trisense::core

#include "core/vo/relocalization.h"

#include <algorithm>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "core/vo/pose_optimizer.h"

namespace trisense::core {

Localization LocalizeAgainstKeyframe(const Map& map, int kf, const Features& features,
                                     const CameraModel& camera, int min_inliers,
                                     const RelocalizationOptions& o) {
  Localization out;
  const Keyframe& k = map.keyframes()[kf];
  std::vector<ProjectedMatch> candidates;
  for (size_t j = 0; j < features.size(); ++j) {
    NearestTwo nearest;
    for (size_t i = 0; i < k.features.size(); ++i) {
      const int id = k.point_of[i];
      if (id < 0 || map.points()[id].bad) continue;
      nearest.Offer(DescriptorDistance(features.Descriptor(j), k.features.Descriptor(i)), id);
    }
    if (nearest.Accept(o.max_distance, o.ratio))
      candidates.push_back({nearest.index, static_cast<int>(j), nearest.best});
  }
  if (static_cast<int>(candidates.size()) < min_inliers) return out;
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (const ProjectedMatch& m : candidates) {
    const Eigen::Vector3d& x = map.points()[m.point].xyz;
    const Eigen::Vector2d& n = features.normalized[m.keypoint];
    object.emplace_back(x.x(), x.y(), x.z());
    image.emplace_back(camera.fx * n.x() + camera.cx, camera.fy * n.y() + camera.cy);
  }
  const cv::Matx33d kmat(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  const auto error_px = static_cast<float>(o.ransac_error_px * std::max(1.0, camera.PixelScale()));
  if (!cv::solvePnPRansac(object, image, kmat, cv::noArray(), rvec, tvec, false,
                          o.ransac_iterations, error_px, o.ransac_confidence, inliers,
                          cv::SOLVEPNP_EPNP) ||
      static_cast<int>(inliers.size()) < min_inliers) {
    return out;
  }
  cv::Mat rmat;
  cv::Rodrigues(rvec, rmat);
  Eigen::Matrix3d r;
  Eigen::Vector3d t;
  cv::cv2eigen(rmat, r);
  cv::cv2eigen(tvec, t);
  Rigid3d pose(r, t);
  std::vector<PoseObservation> obs;
  for (int i : inliers) {
    const ProjectedMatch& m = candidates[i];
    obs.push_back({map.points()[m.point].xyz, features.normalized[m.keypoint],
                   features.SigmaPx(m.keypoint), true});
  }
  const int good = OptimizePose(pose, obs, camera, o.pose);
  if (good < min_inliers) return out;
  out.ok = true;
  out.cam_from_world = pose;
  for (size_t i = 0; i < inliers.size(); ++i) {
    if (obs[i].inlier) out.inliers.push_back(candidates[inliers[i]]);
  }
  return out;
}

}  // namespace trisense::core

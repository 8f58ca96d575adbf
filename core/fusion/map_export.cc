#include "core/fusion/map_export.h"

#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

namespace trisense::core {

std::vector<PointQuality> AssessPoints(const std::vector<Eigen::Vector3d>& points,
                                       const VoResult& vo, const CameraTrack& track,
                                       const std::vector<int>& track_of_frame,
                                       const CameraModel& camera, const MapExportOptions& options) {
  const size_t n = points.size();
  std::vector<Eigen::Matrix3d> info(n, Eigen::Matrix3d::Zero());
  std::vector<double> sq_px(n, 0.0);
  std::vector<PointQuality> q(n);
  const double f = 0.5 * (camera.fx + camera.fy);
  for (size_t fr = 0; fr < vo.frames.size() && fr < track_of_frame.size(); ++fr) {
    const int k = track_of_frame[fr];
    if (k < 0) continue;
    const Rigid3d& cam_from_world = track.cam_from_world[k];
    const Eigen::Vector3d centre = cam_from_world.Inverse().translation;
    for (const FrameObservation& o : vo.frames[fr].observations) {
      if (o.point < 0 || static_cast<size_t>(o.point) >= n || !points[o.point].allFinite())
        continue;
      const Eigen::Vector3d& x = points[o.point];
      const Eigen::Vector3d in_cam = cam_from_world * x;
      if (in_cam.z() <= 0.0) continue;
      const Eigen::Vector3d ray = x - centre;
      const double d = ray.norm();
      const Eigen::Vector3d u = ray / d;
      const double s = o.sigma_px / f;
      info[o.point] += (Eigen::Matrix3d::Identity() - u * u.transpose()) / (d * d * s * s);
      sq_px[o.point] += (f * (in_cam.head<2>() / in_cam.z() - o.normalized)).squaredNorm();
      ++q[o.point].observations;
    }
  }
  for (size_t i = 0; i < n; ++i) {
    PointQuality& p = q[i];
    p.sigma_m = std::numeric_limits<double>::infinity();
    if (p.observations == 0) continue;
    p.reprojection_px = std::sqrt(sq_px[i] / p.observations);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(info[i]);
    const double smallest = eig.eigenvalues()(0);
    if (smallest > 0.0) p.sigma_m = 1.0 / std::sqrt(smallest);
    p.trusted = p.observations >= options.min_observations && p.sigma_m <= options.max_sigma_m &&
                p.reprojection_px <= options.max_reprojection_px;
  }
  return q;
}

}  // namespace trisense::core

#include "core/vo/pose_optimizer.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "core/geometry/rigid3.h"
#include "core/vo/reprojection_error.h"

namespace trisense::core {

namespace {

// exp of a twist (rotation vector, translation), applied on the left.
Rigid3d ExpLeft(const Eigen::Matrix<double, 6, 1>& delta) {
  const Eigen::Vector3d w = delta.head<3>();
  const double angle = w.norm();
  const Eigen::Quaterniond q =
      angle > 1e-12 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / angle))
                    : Eigen::Quaterniond(1, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z()).normalized();
  return Rigid3d(q, delta.tail<3>());
}

}  // namespace

int OptimizePose(Rigid3d& pose, std::vector<PoseObservation>& obs, const CameraModel& camera,
                 const PoseOptimizerOptions& o) {
  const double huber = std::sqrt(kChi2Of2Dof95);
  int inliers = 0;
  for (int round = 0; round < o.rounds; ++round) {
    for (int it = 0; it < o.iterations; ++it) {
      Eigen::Matrix<double, 6, 6> h = Eigen::Matrix<double, 6, 6>::Zero();
      Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
      const Eigen::Matrix3d r = pose.RotationMatrix();
      for (const PoseObservation& ob : obs) {
        if (!ob.inlier) continue;
        const Eigen::Vector3d p = r * ob.point_in_world + pose.translation;
        if (p.z() <= 1e-6) continue;
        const double sx = camera.fx / ob.sigma_px, sy = camera.fy / ob.sigma_px;
        const Eigen::Vector2d e(sx * (ob.normalized.x() - p.x() / p.z()),
                                sy * (ob.normalized.y() - p.y() / p.z()));
        // de/dp = -S dpi/dp; dp/d(delta) = [-[p]x | I] for the left perturbation.
        Eigen::Matrix<double, 2, 3> dpi;
        dpi << 1.0 / p.z(), 0, -p.x() / (p.z() * p.z()), 0, 1.0 / p.z(), -p.y() / (p.z() * p.z());
        dpi.row(0) *= -sx;
        dpi.row(1) *= -sy;
        Eigen::Matrix<double, 3, 6> dp;
        dp.leftCols<3>() = -Skew(p);
        dp.rightCols<3>().setIdentity();
        const Eigen::Matrix<double, 2, 6> j = dpi * dp;
        const double norm = e.norm();
        const double w = norm <= huber ? 1.0 : huber / norm;
        h += w * j.transpose() * j;
        g += w * j.transpose() * e;
      }
      const Eigen::Matrix<double, 6, 1> delta = h.ldlt().solve(-g);
      if (!delta.allFinite()) break;
      pose = ExpLeft(delta) * pose;
      if (delta.norm() < 1e-9) break;
    }
    // Classify: chi-square test on every observation, so rejected ones may come back.
    inliers = 0;
    const Eigen::Matrix3d r = pose.RotationMatrix();
    for (PoseObservation& ob : obs) {
      const Eigen::Vector3d p = r * ob.point_in_world + pose.translation;
      ob.inlier = ReprojectionChi2(p, ob.normalized, camera.fx, camera.fy, ob.sigma_px, 1e-6) <
                  kChi2Of2Dof95;
      inliers += ob.inlier;
    }
    if (inliers < 6) break;
  }
  return inliers;
}

}  // namespace trisense::core

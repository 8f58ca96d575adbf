#include "core/geometry/camera_model.h"

#include <cmath>
#include <numbers>

namespace trisense::core {

CameraModel CameraModel::FromHfov(int width_px, int height_px, double hfov_deg) {
  CameraModel camera;
  camera.width = width_px;
  camera.height = height_px;
  const double half_rad = 0.5 * hfov_deg * std::numbers::pi / 180.0;
  camera.fx = 0.5 * width_px / std::tan(half_rad);
  camera.fy = camera.fx;
  camera.cx = 0.5 * (width_px - 1);
  camera.cy = 0.5 * (height_px - 1);
  return camera;
}

Eigen::Vector2d CameraModel::Distort(const Eigen::Vector2d& xy) const {
  const double x = xy.x();
  const double y = xy.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + k1 * r2 + k2 * r2 * r2;
  return {x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
          y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y};
}

Eigen::Vector2d CameraModel::Undistort(const Eigen::Vector2d& xy_distorted) const {
  if (!HasDistortion()) return xy_distorted;
  // Fixed-point iteration x <- (x_d - tangential(x)) / radial(x).
  Eigen::Vector2d xy = xy_distorted;
  for (int iter = 0; iter < 20; ++iter) {
    const double x = xy.x();
    const double y = xy.y();
    const double r2 = x * x + y * y;
    const double radial = 1.0 + k1 * r2 + k2 * r2 * r2;
    const double dx = 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
    const double dy = p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
    const Eigen::Vector2d next((xy_distorted.x() - dx) / radial, (xy_distorted.y() - dy) / radial);
    if ((next - xy).squaredNorm() < 1e-24) return next;
    xy = next;
  }
  return xy;
}

std::optional<Eigen::Vector2d> CameraModel::Project(const Eigen::Vector3d& x_in_cam) const {
  if (x_in_cam.z() <= 1e-9) return std::nullopt;
  return NormalizedToPixel(x_in_cam.head<2>() / x_in_cam.z());
}

Eigen::Vector2d CameraModel::NormalizedToPixel(const Eigen::Vector2d& xy_undistorted) const {
  const Eigen::Vector2d d = Distort(xy_undistorted);
  return {fx * d.x() + cx, fy * d.y() + cy};
}

Eigen::Vector2d CameraModel::PixelToNormalized(const Eigen::Vector2d& pixel) const {
  return Undistort(Eigen::Vector2d((pixel.x() - cx) / fx, (pixel.y() - cy) / fy));
}

Eigen::Vector3d CameraModel::Unproject(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d xy = PixelToNormalized(pixel);
  return {xy.x(), xy.y(), 1.0};
}

}  // namespace trisense::core

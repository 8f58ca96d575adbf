#include "core/vo/rolling_shutter.h"

#include <Eigen/Geometry>

namespace trisense::core {

FrameMotion MotionBetween(const Rigid3d& cam_from_world0, const Rigid3d& cam_from_world1,
                          double dt_s, double depth) {
  FrameMotion m;
  if (!(dt_s > 0.0)) return m;
  const Rigid3d step = cam_from_world1 * cam_from_world0.Inverse();
  const Eigen::AngleAxisd aa(step.rotation);
  m.angular_rad_per_s = aa.angle() * aa.axis() / dt_s;
  m.linear_per_s = step.translation / dt_s;
  m.depth = depth;
  m.known = true;
  return m;
}

void Undistort(Features& features, const CameraModel& camera, const FrameMotion& motion) {
  const bool correct = motion.known && camera.rolling_shutter_s > 0.0 && motion.depth > 0.0;
  const Eigen::Vector3d& w = motion.angular_rad_per_s;
  const Eigen::Vector3d& b = motion.linear_per_s;
  for (size_t i = 0; i < features.keypoints.size(); ++i) {
    const cv::Point2f& px = features.keypoints[i].pt;
    Eigen::Vector2d x = camera.PixelToNormalized({px.x, px.y});
    if (correct) {
      const double dt = camera.rolling_shutter_s * ((px.y + 0.5) / camera.height - 0.5);
      const Eigen::Vector3d p(x.x(), x.y(), 1.0);
      const Eigen::Vector3d wp = w.cross(p);
      const Eigen::Vector2d rate(wp.x() - x.x() * wp.z() + (b.x() - x.x() * b.z()) / motion.depth,
                                 wp.y() - x.y() * wp.z() + (b.y() - x.y() * b.z()) / motion.depth);
      x -= dt * rate;
    }
    features.normalized[i] = x;
  }
}

}  // namespace trisense::core

#pragma once
// Pinhole camera with radial-tangential (Brown-Conrady, OpenCV order
// k1 k2 p1 p2) distortion. Pixel centres are at integer coordinates; the
// camera frame is OpenCV's (x right, y down, z forward).

#include <Eigen/Core>
#include <optional>

namespace trisense::core {

struct CameraModel {
  int width = 640;    // image width in pixels
  int height = 480;   // image height in pixels
  double fx = 500.0;  // focal length along x, pixels
  double fy = 500.0;  // focal length along y, pixels
  double cx = 319.5;  // principal point x, pixels
  double cy = 239.5;  // principal point y, pixels
  double k1 = 0.0;    // radial distortion, r^2 term
  double k2 = 0.0;    // radial distortion, r^4 term
  double p1 = 0.0;    // tangential distortion
  double p2 = 0.0;    // tangential distortion
  double fps = 10.0;  // frame rate of the camera clock, Hz
  // Rolling shutter: time from the first row's exposure to the last's (0: a
  // global shutter); a frame's timestamp is its middle row's moment.
  double rolling_shutter_s = 0.0;

  // A camera with the given horizontal field of view and a centred principal point.
  static CameraModel FromHfov(int width_px, int height_px, double hfov_deg);

  bool HasDistortion() const { return k1 != 0.0 || k2 != 0.0 || p1 != 0.0 || p2 != 0.0; }

  // The plate detector's pixel sizes (smallest region, sampling strip,
  // morphology) are for a 640-px-wide image; this is what they scale by for
  // this one (areas by its square), so that a wider sensor sees the same angles.
  double PixelScale() const { return width / 640.0; }

  // Normalised undistorted coordinates -> distorted normalised coordinates.
  Eigen::Vector2d Distort(const Eigen::Vector2d& xy) const;
  // Inverse of Distort by fixed-point iteration (converges for the mild
  // distortion of survey cameras).
  Eigen::Vector2d Undistort(const Eigen::Vector2d& xy_distorted) const;

  // Point in the camera frame -> pixel; nullopt behind the camera.
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& x_in_cam) const;
  // Pixel -> unit-depth ray (x, y, 1) in the camera frame.
  Eigen::Vector3d Unproject(const Eigen::Vector2d& pixel) const;
  // Pixel -> normalised undistorted coordinates.
  Eigen::Vector2d PixelToNormalized(const Eigen::Vector2d& pixel) const;
  Eigen::Vector2d NormalizedToPixel(const Eigen::Vector2d& xy_undistorted) const;

  bool InImage(const Eigen::Vector2d& pixel, double border_px = 0.0) const {
    return pixel.x() >= -0.5 + border_px && pixel.y() >= -0.5 + border_px &&
           pixel.x() <= width - 0.5 - border_px && pixel.y() <= height - 0.5 - border_px;
  }
};

}  // namespace trisense::core

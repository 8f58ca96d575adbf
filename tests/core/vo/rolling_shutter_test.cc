// The rolling shutter's correction: a camera's motion between two poses as
// its rates, and each keypoint moved back to the frame's moment by its row's
// exposure offset times its image velocity.
#include "core/vo/rolling_shutter.h"

#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

namespace trisense::core {
namespace {

CameraModel Camera(double readout_s) {
  CameraModel c = CameraModel::FromHfov(640, 480, 60.0);
  c.rolling_shutter_s = readout_s;
  return c;
}

Features OneKeypointAt(float u, float v) {
  Features f;
  f.keypoints.push_back(cv::KeyPoint(u, v, 7.0f));
  f.normalized.resize(1);
  return f;
}

TEST(MotionBetween, TheRatesOfTheStep) {
  const Rigid3d a(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 0));
  const Rigid3d b(Eigen::Quaterniond(Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitY())),
                  Eigen::Vector3d(-0.04, 0, 0));
  const FrameMotion m = MotionBetween(a, b, 0.1, 1.2);
  ASSERT_TRUE(m.known);
  EXPECT_NEAR(m.angular_rad_per_s.y(), 0.2, 1e-12);
  EXPECT_NEAR(m.linear_per_s.x(), -0.4, 1e-12);
  EXPECT_EQ(m.depth, 1.2);
  EXPECT_FALSE(MotionBetween(a, b, 0.0, 1.2).known);
}

// A camera looking down at a deck 1.2 m below, moving 0.4 m/s along its x:
// a point's image moves at -v / Z in normalised units; a row exposed dt
// after the middle row sees it dt * v / Z further on, and is moved back.
TEST(Undistort, EachRowMovedBackByItsExposureOffset) {
  const CameraModel camera = Camera(0.02);
  FrameMotion m;
  m.known = true;
  m.linear_per_s = Eigen::Vector3d(-0.4, 0, 0);  // the scene moves -x in the camera frame
  m.depth = 1.2;
  for (const float v : {0.0f, 239.5f, 479.0f}) {
    Features f = OneKeypointAt(320.0f, v);
    Undistort(f, camera, m);
    const Eigen::Vector2d seen = camera.PixelToNormalized({320.0, v});
    const double dt = 0.02 * ((v + 0.5) / 480.0 - 0.5);
    const double rate_x = (-0.4 - seen.x() * 0.0) / 1.2;
    EXPECT_NEAR(f.normalized[0].x(), seen.x() - dt * rate_x, 1e-12) << v;
    EXPECT_NEAR(f.normalized[0].y(), seen.y(), 1e-12) << v;
  }
  // The first and the last rows are about 20 ms apart: 0.4 m/s x 20 ms at
  // 1.2 m is fx x 0.0067 px of skew (4-5 px at this focal length).
  Features top = OneKeypointAt(320.0f, 0.0f), bottom = OneKeypointAt(320.0f, 479.0f);
  Undistort(top, camera, m);
  Undistort(bottom, camera, m);
  const double skew_px =
      camera.fx * ((top.normalized[0].x() - camera.PixelToNormalized({320.0, 0.0}).x()) -
                   (bottom.normalized[0].x() - camera.PixelToNormalized({320.0, 479.0}).x()));
  EXPECT_NEAR(std::abs(skew_px), camera.fx * 0.4 * 0.02 * (479.0 / 480.0) / 1.2, 1e-9);
  EXPECT_GT(std::abs(skew_px), 3.5);
  EXPECT_LT(std::abs(skew_px), 6.0);
}

TEST(Undistort, NothingToCorrectWithoutAReadoutOrAMotion) {
  FrameMotion m;
  m.known = true;
  m.linear_per_s = Eigen::Vector3d(-0.4, 0, 0);
  Features f = OneKeypointAt(100.0f, 50.0f);
  Undistort(f, Camera(0.0), m);
  EXPECT_TRUE(f.normalized[0].isApprox(Camera(0.0).PixelToNormalized({100.0, 50.0}), 1e-15));
  m.known = false;
  Undistort(f, Camera(0.02), m);
  EXPECT_TRUE(f.normalized[0].isApprox(Camera(0.02).PixelToNormalized({100.0, 50.0}), 1e-15));
}

}  // namespace
}  // namespace trisense::core

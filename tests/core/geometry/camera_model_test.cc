#include "core/geometry/camera_model.h"

#include <gtest/gtest.h>

namespace trisense::core {
namespace {

CameraModel Distorted() {
  CameraModel c = CameraModel::FromHfov(640, 480, 60.0);
  c.k1 = -0.05;
  c.k2 = 0.01;
  c.p1 = 3e-4;
  c.p2 = -2e-4;
  return c;
}

TEST(CameraModel, FromHfovGivesTheFieldOfView) {
  const CameraModel c = CameraModel::FromHfov(640, 480, 60.0);
  // The left and right image borders are 30 degrees off axis.
  const Eigen::Vector3d right = c.Unproject({639.5, c.cy});
  EXPECT_NEAR(std::atan(right.x()) * 180.0 / M_PI, 30.0, 1e-9);
}

TEST(CameraModel, UndistortInvertsDistortAcrossTheImage) {
  const CameraModel c = Distorted();
  for (double u = -0.5; u <= 640; u += 40) {
    for (double v = -0.5; v <= 480; v += 40) {
      const Eigen::Vector2d pixel(u, v);
      const Eigen::Vector3d ray = c.Unproject(pixel);
      const std::optional<Eigen::Vector2d> back = c.Project(2.5 * ray);
      ASSERT_TRUE(back.has_value());
      EXPECT_NEAR((*back - pixel).norm(), 0.0, 1e-9) << u << " " << v;
    }
  }
}

TEST(CameraModel, DistortionMatchesTheOpenCvFormula) {
  const CameraModel c = Distorted();
  const double x = 0.3, y = -0.2;
  const double r2 = x * x + y * y;
  const double radial = 1 + c.k1 * r2 + c.k2 * r2 * r2;
  const Eigen::Vector2d expected(x * radial + 2 * c.p1 * x * y + c.p2 * (r2 + 2 * x * x),
                                 y * radial + c.p1 * (r2 + 2 * y * y) + 2 * c.p2 * x * y);
  EXPECT_NEAR((c.Distort({x, y}) - expected).norm(), 0.0, 1e-15);
}

TEST(CameraModel, PointsBehindTheCameraDoNotProject) {
  EXPECT_FALSE(Distorted().Project({0.1, 0.1, -1.0}).has_value());
}

}  // namespace
}  // namespace trisense::core

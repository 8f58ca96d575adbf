// Principal axes: the line through points along a direction, the normal of
// points on a plane, the spread in order.
#include "core/geometry/principal_axes.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace trisense::core {
namespace {

TEST(PrincipalAxes, LineAndPlaneOfKnownPoints) {
  const Eigen::Vector3d d = Eigen::Vector3d(1, 2, 0.5).normalized();
  const Eigen::Vector3d u = d.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d c(0.3, -1, 2);
  std::vector<Eigen::Vector3d> points;
  for (int i = -5; i <= 5; ++i) {
    for (int j = -1; j <= 1; ++j) points.push_back(c + 0.2 * i * d + 0.01 * j * u);
  }
  const PrincipalAxes a = FitPrincipalAxes(points);
  EXPECT_TRUE(a.mean.isApprox(c, 1e-12));
  EXPECT_NEAR(std::abs(a.LineDirection().dot(d)), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(a.PlaneNormal().dot(d.cross(u))), 1.0, 1e-9);  // all on the plane of d, u
  EXPECT_GT(a.spread[0], a.spread[1]);
  EXPECT_NEAR(a.spread[2], 0.0, 1e-12);
  // Two points: still a line.
  const PrincipalAxes two = FitPrincipalAxes({c, c + d});
  EXPECT_NEAR(std::abs(two.LineDirection().dot(d)), 1.0, 1e-12);
}

}  // namespace
}  // namespace trisense::core

#include <gtest/gtest.h>

#include <random>

#include "core/geometry/alignment.h"
#include "core/geometry/triangulation.h"

namespace trisense::core {
namespace {

TEST(Triangulation, DltRecoversThePointFromThreeViews) {
  const Eigen::Vector3d x(0.3, -0.2, 2.0);
  std::vector<ViewRay> views;
  for (int i = 0; i < 3; ++i) {
    const Rigid3d cam(Eigen::Quaterniond(Eigen::AngleAxisd(0.05 * i, Eigen::Vector3d::UnitY())),
                      Eigen::Vector3d(-0.2 * i, 0.01 * i, 0));
    const Eigen::Vector3d c = cam * x;
    views.push_back({cam, c.head<2>() / c.z()});
  }
  const std::optional<Eigen::Vector3d> found = TriangulateDlt(views);
  ASSERT_TRUE(found.has_value());
  EXPECT_NEAR((*found - x).norm(), 0.0, 1e-9);
  EXPECT_GT(MaxParallaxRad(views, x), 0.1);
  EXPECT_FALSE(TriangulateDlt({views[0]}).has_value());
}

TEST(Alignment, UmeyamaRecoversASimilarity) {
  std::mt19937 gen(1);
  std::uniform_real_distribution<double> u(-3, 3);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized()));
  const double scale = 0.37;
  const Eigen::Vector3d t(1, -2, 0.5);
  std::vector<Eigen::Vector3d> a, b;
  for (int i = 0; i < 50; ++i) {
    a.push_back({u(gen), u(gen), u(gen)});
    b.push_back(q * (scale * a.back()) + t);
  }
  const Sim3d s = AlignUmeyama(a, b, true);
  EXPECT_NEAR(s.scale, scale, 1e-9);
  EXPECT_NEAR((s.rigid.translation - t).norm(), 0.0, 1e-9);
  EXPECT_NEAR(s.rigid.rotation.angularDistance(q), 0.0, 1e-9);
  // Rigid alignment keeps the scale at one.
  EXPECT_DOUBLE_EQ(AlignUmeyama(a, b, false).scale, 1.0);
}

}  // namespace
}  // namespace trisense::core

// The deck's surface from map points: each cell's median height (robust to
// a stray point), holes filled from their neighbours, bilinear in between.
#include "core/plans/height_field.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace trisense::core {
namespace {

double Plane(double x, double y) { return 0.3 + 0.01 * x + 0.02 * y; }

std::vector<Eigen::Vector3d> PointsOnPlane(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) {
    const double x = 4.0 * u(rng), y = 2.0 * u(rng) - 1.0;
    points.push_back({x, y, Plane(x, y)});
  }
  return points;
}

const PlanExtent kExtent{0.0, 4.0, -1.0, 1.0};

TEST(HeightField, RecoversATiltedDeck) {
  const HeightField field(PointsOnPlane(20000, 1), kExtent, 0.1);
  ASSERT_FALSE(field.empty());
  for (double x : {0.35, 1.0, 2.55, 3.6})
    for (double y : {-0.6, 0.0, 0.45}) EXPECT_NEAR(field.At(x, y), Plane(x, y), 2e-3) << x << y;
}

TEST(HeightField, AStrayPointMovesNoCell) {
  std::vector<Eigen::Vector3d> points = PointsOnPlane(20000, 2);
  for (int i = 0; i < 3; ++i) points.push_back({2.05, 0.05, 1000.0});  // a few far above
  const HeightField field(points, kExtent, 0.1);
  EXPECT_NEAR(field.At(2.05, 0.05), Plane(2.05, 0.05), 3e-3);
}

TEST(HeightField, HolesTakeTheirNeighboursAndTooFewPointsMakeNone) {
  std::vector<Eigen::Vector3d> points;
  for (const Eigen::Vector3d& p : PointsOnPlane(20000, 3)) {
    if (p.x() < 1.8 || p.x() > 2.2) points.push_back(p);  // a strip with no points
  }
  const HeightField field(points, kExtent, 0.1);
  EXPECT_NEAR(field.At(2.0, 0.0), Plane(2.0, 0.0), 5e-3);
  // Two points per cell at most: no cell has a median of its own.
  const HeightField sparse({{0.05, 0.05, 1.0}, {0.06, 0.05, 1.0}}, kExtent, 0.1);
  EXPECT_TRUE(sparse.empty());
}

}  // namespace
}  // namespace trisense::core

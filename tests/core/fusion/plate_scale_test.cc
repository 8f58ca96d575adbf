// PlateSizeScaleSigma (core/fusion/fusion_run.h): how well the plate edges
// fix the metre, from the scatter of each edge's own scale in the VO map.
#include <gtest/gtest.h>

#include <vector>

#include "core/fusion/fusion_run.h"

namespace trisense::core {
namespace {

// Edge e: n points a checker cell apart along x at y = e, each distance
// between two of them measured in map units at `units_per_m`.
void AddEdge(int edge, int n, double units_per_m, std::vector<Eigen::Vector3d>* xyz,
             std::vector<PatternDistance>* distances) {
  constexpr double kCellM = 0.1;
  const int first = static_cast<int>(xyz->size());
  for (int i = 0; i < n; ++i) xyz->push_back(units_per_m * Eigen::Vector3d(i * kCellM, edge, 0.0));
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      distances->push_back({first + a, first + b, (b - a) * kCellM, edge});
}

TEST(PlateSizeScaleSigma, IsZeroWhenEveryEdgeAgreesWhateverTheMapsUnit) {
  std::vector<Eigen::Vector3d> xyz;
  std::vector<PatternDistance> distances;
  for (int edge = 0; edge < 4; ++edge) AddEdge(edge, 5, 3.7, &xyz, &distances);
  const PlateScaleSpread spread = PlateSizeScaleSigma(xyz, distances);
  EXPECT_EQ(spread.edges, 4);
  EXPECT_DOUBLE_EQ(spread.effective_edges, 4.0);
  EXPECT_NEAR(spread.sigma, 0.0, 1e-12);
}

// Two equal edges at +1 % and -1 %: the standard error of their mean, 1 %,
// however many distances each edge's five points give (ten), since they share
// the points.
TEST(PlateSizeScaleSigma, CountsAnEdgeOnceHoweverManyDistancesItsPointsGive) {
  std::vector<Eigen::Vector3d> xyz;
  std::vector<PatternDistance> distances;
  AddEdge(0, 5, 1.01, &xyz, &distances);
  AddEdge(1, 5, 0.99, &xyz, &distances);
  ASSERT_EQ(distances.size(), 20u);
  const PlateScaleSpread spread = PlateSizeScaleSigma(xyz, distances);
  EXPECT_EQ(spread.edges, 2);
  EXPECT_NEAR(spread.sigma, 0.01, 1e-9);
}

// A short edge weighs by its length: the same two long edges and a third,
// a twentieth of their length, 5 % off, leave the sigma near 1 %.
TEST(PlateSizeScaleSigma, WeighsEachEdgeByItsLength) {
  std::vector<Eigen::Vector3d> xyz;
  std::vector<PatternDistance> distances;
  AddEdge(0, 5, 1.01, &xyz, &distances);
  AddEdge(1, 5, 0.99, &xyz, &distances);
  AddEdge(2, 2, 1.05, &xyz, &distances);  // one 0.1 m distance; the others sum 2 m
  const PlateScaleSpread spread = PlateSizeScaleSigma(xyz, distances);
  EXPECT_EQ(spread.edges, 3);
  EXPECT_NEAR(spread.effective_edges, 4.1 * 4.1 / 8.01, 1e-9);
  EXPECT_GT(spread.sigma, 0.01);
  EXPECT_LT(spread.sigma, 0.013);
}

TEST(PlateSizeScaleSigma, HasNoSpreadFromASingleEdge) {
  std::vector<Eigen::Vector3d> xyz;
  std::vector<PatternDistance> distances;
  AddEdge(0, 5, 1.02, &xyz, &distances);
  const PlateScaleSpread spread = PlateSizeScaleSigma(xyz, distances);
  EXPECT_EQ(spread.edges, 1);
  EXPECT_LT(spread.sigma, 0.0);
}

}  // namespace
}  // namespace trisense::core

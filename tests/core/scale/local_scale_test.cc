// Eq. (2) on a trajectory of known scale: a straight survey whose map is
// metric / 2 between the first and second leading edge and metric / 4 after
// it. The local scales come out as 2 and 4, the global scale as their
// length-weighted blend, and applying the local ones restores the metric
// camera centres and map points.
#include "core/scale/local_scale.h"

#include <gtest/gtest.h>

namespace trisense::core {
namespace {

using Eigen::Vector3d;

constexpr int kFrames = 41;
const Vector3d kDirection = Vector3d(3, 4, 0) / 5.0;  // the survey line, in map axes

// Metres per map unit of the step into frame k (from frame k - 1).
double TrueScale(int k) { return k <= 20 ? 2.0 : 4.0; }

// True centres 0.1 m apart; the map's centres with the steps shrunk by the true scale.
std::vector<Vector3d> MetricCentres() {
  std::vector<Vector3d> c;
  for (int k = 0; k < kFrames; ++k) c.push_back(0.1 * k * kDirection);
  return c;
}
std::vector<Vector3d> MapCentres() {
  std::vector<Vector3d> c = {Vector3d::Zero()};
  for (int k = 1; k < kFrames; ++k) c.push_back(c.back() + 0.1 / TrueScale(k) * kDirection);
  return c;
}

Tssm Edge(int p, int k, double fraction, bool entering, double l_m) {
  Tssm t;
  t.p = p;
  t.crossing.k = k;
  t.crossing.fraction = fraction;
  t.crossing.entering = entering;
  t.l_m = l_m;
  return t;
}

// Leading edges at frames 10, 20, 30 (1, 2, 3 m along), trailing edges 0.6 m
// later; the encoder reads 5 m at the start and is exact.
std::vector<Tssm> Tssms() {
  return {Edge(1, 10, 0.0, true, 6.0),  Edge(2, 16, 0.0, false, 6.6), Edge(3, 20, 0.0, true, 7.0),
          Edge(4, 26, 0.0, false, 7.6), Edge(5, 30, 0.0, true, 8.0),  Edge(6, 36, 0.0, false, 8.6)};
}

TEST(LocalScale, EachSegmentGetsItsOwnScale) {
  const LocalScales s = EstimateLocalScales(Tssms(), MapCentres());
  ASSERT_EQ(s.segments.size(), 2u);
  EXPECT_EQ(s.segments[0].p_from, 1);
  EXPECT_EQ(s.segments[0].p_to, 3);
  EXPECT_NEAR(s.segments[0].scale, 2.0, 1e-12);
  EXPECT_NEAR(s.segments[1].scale, 4.0, 1e-12);
  ASSERT_EQ(s.per_track.size(), static_cast<size_t>(kFrames));
  // Before the first and after the last leading edge: the nearest segment's.
  for (int k = 0; k < kFrames; ++k)
    EXPECT_NEAR(s.per_track[k], TrueScale(k), 1e-12) << "step into frame " << k;
}

TEST(LocalScale, GlobalScaleIsTheFirstToLastRatio) {
  // 2 m of encoder over 10 * 0.05 + 10 * 0.025 = 0.75 map units.
  const LocalScales s = EstimateGlobalScale(Tssms(), MapCentres());
  ASSERT_EQ(s.segments.size(), 1u);
  EXPECT_NEAR(s.segments[0].scale, 2.0 / 0.75, 1e-12);
}

TEST(LocalScale, EdgesBetweenFramesUseThePartialSegments) {
  // A constant 2.5 m per unit and leading edges part-way between frames.
  std::vector<Vector3d> g;
  for (int k = 0; k < kFrames; ++k) g.push_back(0.1 / 2.5 * k * kDirection);
  const std::vector<Tssm> t = {Edge(1, 7, 0.3, true, 5.73), Edge(2, 13, 0.3, false, 6.33),
                               Edge(3, 24, 0.9, true, 7.49)};
  const LocalScales s = EstimateLocalScales(t, g);
  ASSERT_EQ(s.segments.size(), 1u);
  EXPECT_NEAR(s.segments[0].scale, 2.5, 1e-9);
}

TEST(LocalScale, FewerThanTwoLeadingEdgesGiveNoScale) {
  const std::vector<Tssm> t = {Edge(1, 10, 0.0, true, 6.0), Edge(2, 16, 0.0, false, 6.6)};
  EXPECT_TRUE(EstimateLocalScales(t, MapCentres()).per_track.empty());
  EXPECT_TRUE(EstimateGlobalScale(t, MapCentres()).per_track.empty());
}

TEST(ApplyScales, RestoresMetricCentresAndPoints) {
  const std::vector<Vector3d> map = MapCentres(), metric = MetricCentres();
  const Eigen::Quaterniond down(Eigen::AngleAxisd(M_PI, Vector3d::UnitX()));
  CameraTrack track;
  for (int k = 0; k < kFrames; ++k) {
    track.frame.push_back(k);
    track.t_s.push_back(0.2 * k);
    track.cam_from_world.push_back(Rigid3d(down, -(down * map[k])));
  }
  // Map points 0.3 m to the side of frames 5 and 25, seen first from there.
  const Vector3d side = Vector3d(-4, 3, 0) / 5.0;
  std::vector<Vector3d> points = {map[5] + 0.3 / TrueScale(5) * side,
                                  map[25] + 0.3 / TrueScale(25) * side, Vector3d(1, 1, 1)};
  const std::vector<int> anchor = {5, 25, -1};
  ApplyScales(EstimateLocalScales(Tssms(), map), track, points, anchor);
  for (int k = 0; k < kFrames; ++k) {
    EXPECT_LT((track.cam_from_world[k].Inverse().translation - metric[k]).norm(), 1e-12)
        << "frame " << k;
    EXPECT_TRUE(track.cam_from_world[k].rotation.isApprox(down));
  }
  EXPECT_LT((points[0] - (metric[5] + 0.3 * side)).norm(), 1e-12);
  EXPECT_LT((points[1] - (metric[25] + 0.3 * side)).norm(), 1e-12);
  EXPECT_EQ(points[2], Vector3d(1, 1, 1));  // no anchor: left alone
}

}  // namespace
}  // namespace trisense::core

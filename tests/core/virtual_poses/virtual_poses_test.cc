// Eq. (1) on skew lines with hand-computed answers, and the crossings of a
// hand-built plate by a straight track.
#include "core/virtual_poses/virtual_poses.h"

#include <gtest/gtest.h>

#include <random>

namespace trisense::core {
namespace {

using Eigen::Vector3d;

TEST(ClosestOnSegmentLine, PerpendicularSkewLines) {
  // Edge: the line x = 0, z = 1 along y. Segment: from (-1, 5, 0) along x.
  // The segment's point closest to the edge is (0, 5, 0), half-way.
  const auto c = ClosestOnSegmentLine({0, 0, 1}, {0, 1, 0}, {-1, 5, 0}, {2, 0, 0});
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->s, 0.5, 1e-12);
  EXPECT_TRUE(c->point.isApprox(Vector3d(0, 5, 0), 1e-12));
}

TEST(ClosestOnSegmentLine, ObliqueSkewLines) {
  // Edge (1 + t, t, 1); segment (0, -2 + 4 s, 0). The squared distance
  // (1 + t)^2 + (t + 2 - 4 s)^2 + 1 is least at t = -1, s = 1/4: (0, -1, 0).
  const auto c = ClosestOnSegmentLine({1, 0, 1}, {1, 1, 0}, {0, -2, 0}, {0, 4, 0});
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->s, 0.25, 1e-12);
  EXPECT_TRUE(c->point.isApprox(Vector3d(0, -1, 0), 1e-12));
}

TEST(ClosestOnSegmentLine, ConnectingVectorIsPerpendicularToBothLines) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  const auto random = [&] { return Vector3d(n(rng), n(rng), n(rng)); };
  for (int i = 0; i < 200; ++i) {
    const Vector3d p1 = random(), d1 = random(), p2 = random(), d2 = random();
    const auto c = ClosestOnSegmentLine(p1, d1, p2, d2);
    ASSERT_TRUE(c);
    // The edge's closest point to c->point, and the two lines' common normal.
    const Vector3d on_edge = p1 + d1.dot(c->point - p1) / d1.squaredNorm() * d1;
    const Vector3d gap = c->point - on_edge;
    EXPECT_NEAR(gap.dot(d1.normalized()), 0.0, 1e-9);
    EXPECT_NEAR(gap.dot(d2.normalized()), 0.0, 1e-9);
  }
}

TEST(ClosestOnSegmentLine, ParallelLinesHaveNoCrossing) {
  EXPECT_FALSE(ClosestOnSegmentLine({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-2, 0, 0}));
}

// A 0.6 x 0.3 plate on the deck z = 0, x in [2, 2.6], y in [-0.15, 0.15],
// edges counter-clockwise seen from above.
PlateMap OnePlate() {
  PlateMap map;
  PlateEdges plate;
  plate.id = 0;
  const Vector3d c[4] = {{2, -0.15, 0}, {2.6, -0.15, 0}, {2.6, 0.15, 0}, {2, 0.15, 0}};
  for (int i = 0; i < 4; ++i) {
    EdgeLine& e = plate.edges[i];
    const Vector3d a = c[i], b = c[(i + 1) % 4];
    e.point = 0.5 * (a + b);
    e.direction = (b - a).normalized();
    e.t_begin = -0.5 * (b - a).norm();
    e.t_end = 0.5 * (b - a).norm();
    e.points = 2;
    e.valid = true;
  }
  map.plates.push_back(plate);
  return map;
}

TEST(FindCrossings, StraightTrackOverOnePlate) {
  // Camera 1.2 m above the deck looking down, every 0.3 m along y = 0.05 at
  // 5 Hz; the GPR origin on the deck 0.03 m ahead (camera x = world x).
  const Eigen::Quaterniond down(Eigen::AngleAxisd(M_PI, Vector3d::UnitX()));
  const Rigid3d cam_from_gpr(Eigen::Quaterniond::Identity(), Vector3d(0.03, 0, 1.2));
  CameraTrack track;
  for (int k = 0; k < 15; ++k) {
    const Vector3d centre(0.3 * k - 0.03, 0.05, 1.2);
    track.frame.push_back(k);
    track.t_s.push_back(0.2 * k);
    track.cam_from_world.push_back(Rigid3d(down, -(down * centre)));
  }
  const std::vector<Crossing> x = FindCrossings(OnePlate(), track, cam_from_gpr, 1.0);
  ASSERT_EQ(x.size(), 2u);
  // In at x = 2.0: between frames 6 (1.8) and 7 (2.1), two thirds along.
  EXPECT_TRUE(x[0].entering);
  EXPECT_EQ(x[0].side, 3);
  EXPECT_EQ(x[0].k, 6);
  EXPECT_NEAR(x[0].fraction, 2.0 / 3.0, 1e-9);
  EXPECT_NEAR(x[0].t_s, 1.2 + 0.2 * 2.0 / 3.0, 1e-9);
  EXPECT_TRUE(x[0].gpr.isApprox(Vector3d(2.0, 0.05, 0.0), 1e-9));
  // The virtual camera pose is interpolated at the same fraction.
  EXPECT_TRUE(x[0].cam_from_world.Inverse().translation.isApprox(Vector3d(1.97, 0.05, 1.2), 1e-9));
  // Out at x = 2.6: between frames 8 (2.4) and 9 (2.7).
  EXPECT_FALSE(x[1].entering);
  EXPECT_EQ(x[1].side, 1);
  EXPECT_EQ(x[1].k, 8);
  EXPECT_NEAR(x[1].fraction, 2.0 / 3.0, 1e-9);
}

// A GPR origin exactly on an edge at a frame's moment, the track above the
// deck and sinking (map units before the scale): the closest point of the
// two 3D lines lies a hair beyond the segment the side test found, and the
// crossing is still taken, at the frame.
TEST(FindCrossings, ACrossingAtAFramesOwnMomentIsTaken) {
  const Eigen::Quaterniond down(Eigen::AngleAxisd(M_PI, Vector3d::UnitX()));
  const Rigid3d cam_from_gpr(Eigen::Quaterniond::Identity(), Vector3d(0, 0, 1.2));
  CameraTrack track;
  for (int k = 0; k < 15; ++k) {
    const Vector3d centre(0.3 * k - 0.1, 0.05, 1.2 + 0.13 - 0.01 * k);  // frame 7 at x = 2.0
    track.frame.push_back(k);
    track.t_s.push_back(0.2 * k);
    track.cam_from_world.push_back(Rigid3d(down, -(down * centre)));
  }
  const std::vector<Crossing> x = FindCrossings(OnePlate(), track, cam_from_gpr, 1.0);
  ASSERT_EQ(x.size(), 2u);
  EXPECT_EQ(x[0].side, 3);
  EXPECT_EQ(x[0].k, 6);
  EXPECT_DOUBLE_EQ(x[0].fraction, 1.0);
  EXPECT_NEAR(x[0].t_s, 1.4, 1e-12);
  EXPECT_TRUE(x[0].gpr.isApprox(Vector3d(2.0, 0.05, 0.06), 1e-9));
}

TEST(FindCrossings, TrackBesideThePlateDoesNotCrossIt) {
  const Eigen::Quaterniond down(Eigen::AngleAxisd(M_PI, Vector3d::UnitX()));
  const Rigid3d cam_from_gpr(Eigen::Quaterniond::Identity(), Vector3d(0, 0, 1.2));
  CameraTrack track;
  for (int k = 0; k < 15; ++k) {
    const Vector3d centre(0.3 * k, 0.5, 1.2);  // y = 0.5: beyond the plate's side
    track.frame.push_back(k);
    track.t_s.push_back(0.2 * k);
    track.cam_from_world.push_back(Rigid3d(down, -(down * centre)));
  }
  EXPECT_TRUE(FindCrossings(OnePlate(), track, cam_from_gpr, 1.0).empty());
}

}  // namespace
}  // namespace trisense::core

#include "sim/trajectory/cart_path.h"

#include <gtest/gtest.h>

#include "sim/trajectory/cart_motion.h"

namespace trisense::sim {
namespace {

TrajectoryConfig ThreePasses() {
  TrajectoryConfig c;
  c.passes = 3;
  c.start_x_m = 1.0;
  c.end_x_m = 6.0;
  c.pass_spacing_m = 0.05;
  c.turn_radius_m = 0.5;
  c.lateral_wander_m = 0.0;
  return c;
}

TEST(CartPath, UTurnsShiftEachPassBySpacingAndReverseIt) {
  const TrajectoryConfig c = ThreePasses();
  const CartPath path(c, 1);
  ASSERT_EQ(path.pass_intervals().size(), 3u);
  for (int p = 0; p < 3; ++p) {
    const auto [a, b] = path.pass_intervals()[p];
    const PathPoint mid = path.At(0.5 * (a + b));
    // Independent of the turn construction: where the pass lies and where it heads.
    EXPECT_NEAR(mid.y_m, c.line_y_m + p * c.pass_spacing_m, 1e-3) << "pass " << p;
    EXPECT_NEAR(std::cos(mid.heading_rad), p % 2 == 0 ? 1.0 : -1.0, 1e-6);
    EXPECT_NEAR(b - a, c.end_x_m - c.start_x_m, 5e-3);
  }
}

TEST(CartPath, TurnLengthMatchesTheArcs) {
  const TrajectoryConfig c = ThreePasses();
  const CartPath path(c, 1);
  const double a = std::acos((c.pass_spacing_m + 2 * c.turn_radius_m) / (4 * c.turn_radius_m));
  const double turn = c.turn_radius_m * (M_PI + 4 * a);
  EXPECT_NEAR(path.pass_intervals()[1].first - path.pass_intervals()[0].second, turn, 5e-3);
}

TEST(CartPath, WanderMakesThePathLongerThanTheLine) {
  TrajectoryConfig c = ThreePasses();
  c.passes = 1;
  c.lateral_wander_m = 0.03;
  const CartPath path(c, 4);
  const double line = c.end_x_m - c.start_x_m;
  // A 3 cm rms wander at 2 m wavelength adds about (2 pi A / lambda)^2 / 2 ~ 0.4 %.
  EXPECT_GT(path.length_m(), line * 1.001);
  EXPECT_LT(path.length_m(), line * 1.02);
  double rms = 0.0;
  int n = 0;
  for (double s = 0.5; s < path.length_m() - 0.5; s += 0.01, ++n)
    rms += std::pow(path.At(s).y_m - c.line_y_m, 2);
  EXPECT_NEAR(std::sqrt(rms / n), c.lateral_wander_m, 0.015);
}

TEST(CartMotion, TimeAndPathLengthAreInverse) {
  Scenario s;
  s.trajectory = ThreePasses();
  const CartMotion motion(s);
  for (double t = 0.0; t < motion.duration_s(); t += 1.7) {
    EXPECT_NEAR(motion.TimeAtPathLength(motion.PathLengthAt(t)), t, 1e-6);
  }
  // Mean speed close to the configured one on a straight.
  const double t0 = motion.TimeAtPathLength(2.0);
  const double t1 = motion.TimeAtPathLength(4.0);
  EXPECT_NEAR(2.0 / (t1 - t0), s.trajectory.speed_mps, 0.1 * s.trajectory.speed_mps);
}

TEST(CartMotion, CameraSitsOnTheMastAboveTheGprOrigin) {
  Scenario s;
  s.trajectory = ThreePasses();
  s.trajectory.tilt_jitter_deg = 0.0;
  s.camera.height_m = 1.3;
  s.rig.gpr_offset_x_m = 0.05;
  const CartMotion motion(s);
  const double t = motion.TimeAtPathLength(2.5);
  const core::Rigid3d gpr = motion.DeckFromGpr(t);
  const core::Rigid3d cam = motion.DeckFromCamera(t);
  EXPECT_NEAR(cam.translation.z(), 1.3, 1e-9);
  EXPECT_NEAR(gpr.translation.z(), 0.0, 1e-12);
  // The GPR origin is 5 cm ahead of the camera's nadir (along +x on pass 1).
  EXPECT_NEAR(gpr.translation.x() - cam.translation.x(), 0.05, 1e-6);
  // Optical axis straight down.
  EXPECT_NEAR((cam.rotation * Eigen::Vector3d::UnitZ()).z(), -1.0, 1e-9);
}

}  // namespace
}  // namespace trisense::sim

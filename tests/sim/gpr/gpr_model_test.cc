// The GPR model's travel times against the closed-form laws of DESIGN.md 8.
#include "sim/gpr/gpr_model.h"

#include <gtest/gtest.h>

namespace trisense::sim {
namespace {

struct GprSetup {
  Scenario s;
  double depth_top_m = 0.06;
  double bar_x_m = 1.0;
};

GprSetup Bare() {
  GprSetup u;
  u.s.deck.length_m = 2.0;
  u.s.deck.width_m = 2.0;
  u.s.deck.eps_r = 8.0;
  u.s.deck.slab_thickness_m = 2.0;  // no slab echo in the window
  u.s.gpr.samples = 1024;
  u.s.gpr.range_ns = 8.0;
  u.s.gpr.time_zero_ns = 0.8;
  u.s.gpr.antenna_height_m = 0.03;
  return u;
}

// Energy centroid, ns, of trace `with` minus trace `without` in [t0, t1].
double EchoTime(const std::vector<float>& with, const std::vector<float>& without, double dt,
                double t0, double t1) {
  double w = 0.0, e = 0.0;
  for (int k = static_cast<int>(t0 / dt); k <= static_cast<int>(t1 / dt); ++k) {
    const double d = with[k] - without[k];
    w += k * dt * d * d;
    e += d * d;
  }
  return w / e;
}

TEST(GprModel, RebarApexAndFlanksFollowTheTravelTimeLaw) {
  GprSetup u = Bare();
  const World with(u.s, {{false, u.bar_x_m, u.depth_top_m, 0.016}});
  const World without(u.s, {});
  const GprModel a(u.s.gpr, with);
  const GprModel b(u.s.gpr, without);
  const double c = kSpeedOfLightMPerNs;
  const double v = c / std::sqrt(u.s.deck.eps_r);
  const double dt = a.sample_interval_ns();
  std::vector<float> ta(u.s.gpr.samples), tb(u.s.gpr.samples);
  for (double x : {0.0, 0.03, 0.06, 0.1, 0.15, 0.2}) {
    a.Trace(AntennaPose{Eigen::Vector2d(u.bar_x_m + x, 0.0), 0.0}, ta);
    b.Trace(AntennaPose{Eigen::Vector2d(u.bar_x_m + x, 0.0), 0.0}, tb);
    // t = t0 + 2h/c + 2 sqrt(d^2 + x^2) / v
    const double expected = u.s.gpr.time_zero_ns + 2 * u.s.gpr.antenna_height_m / c +
                            2 * std::hypot(u.depth_top_m, x) / v;
    const double measured = EchoTime(ta, tb, dt, expected - 0.7, expected + 0.7);
    EXPECT_NEAR(measured, expected, dt) << "offset " << x << " m";
  }
}

TEST(GprModel, PlateShareRampsOverTheEdge) {
  GprSetup u = Bare();
  u.s.landmarks.push_back({1.0, 0.0, 0.0, 0.6, 0.3, 0.006});
  const World world(u.s, {});
  const GprModel m(u.s.gpr, world);
  EXPECT_NEAR(m.PlateShare({1.0, 0.0}), 1.0, 1e-6);
  EXPECT_NEAR(m.PlateShare({0.2, 0.0}), 0.0, 1e-9);
  // Monotone across the leading edge, half way just outside it (the outline
  // is grown by the calibrated edge growth).
  double previous = -1.0;
  for (double x = 0.6; x <= 0.8; x += 0.002) {
    const double share = m.PlateShare({x, 0.0});
    EXPECT_GE(share, previous - 1e-12);
    previous = share;
  }
  EXPECT_NEAR(
      m.PlateShare(
          {0.7 - GprCalibration().edge_growth_per_wavelength * kSpeedOfLightMPerNs / 1.6, 0.0}),
      0.5, 1e-6);
}

TEST(GprModel, PlateEchoesAtItsHeightAndBScanIsQuantisedAndDeterministic) {
  GprSetup u = Bare();
  u.s.landmarks.push_back({1.0, 0.0, 0.0, 0.6, 0.3, 0.006});
  const World world(u.s, {});
  const GprModel m(u.s.gpr, world);
  std::vector<float> on(u.s.gpr.samples), off(u.s.gpr.samples);
  m.Trace(AntennaPose{Eigen::Vector2d(1.0, 0.0), 0.0}, on);
  m.Trace(AntennaPose{Eigen::Vector2d(0.2, 0.0), 0.0}, off);
  // Over the plate the echo moves 2 * thickness / c earlier and grows.
  const double c = kSpeedOfLightMPerNs;
  const double t_plate = u.s.gpr.time_zero_ns + 2 * (u.s.gpr.antenna_height_m - 0.006) / c;
  int peak = 0;
  const int k0 = static_cast<int>((t_plate - 0.1) / m.sample_interval_ns());
  for (int k = k0; k < k0 + 30; ++k) {
    if (std::abs(on[k] - off[k]) > std::abs(on[peak] - off[peak])) peak = k;
  }
  EXPECT_NEAR(peak * m.sample_interval_ns(), t_plate, 0.05);
  const std::vector<AntennaPose> poses = {{Eigen::Vector2d(0.5, 0), 0},
                                          {Eigen::Vector2d(1.0, 0), 0}};
  const std::vector<std::int32_t> one = m.BScan(poses, 3, 1);
  EXPECT_EQ(m.BScan(poses, 3, 2), one);
  EXPECT_NE(m.BScan(poses, 4, 1), one);
  for (std::int32_t v : one) EXPECT_LE(std::abs(v), 32767);
}

}  // namespace
}  // namespace trisense::sim

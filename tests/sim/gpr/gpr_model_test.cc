// The GPR model's travel times against the closed-form laws of DESIGN.md 8.
#include "sim/gpr/gpr_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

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
      m.PlateShare({0.7 - GprCalibration().edge_growth_per_offset * u.s.gpr.tx_rx_offset_m, 0.0}),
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

// gpr.ringing: the antenna's decaying oscillation after the direct wave,
// the same in every scan, nothing before it.
TEST(GprModel, RingingDecaysAfterTheDirectWaveInEveryScan) {
  GprSetup u = Bare();
  const World world(u.s, {});
  const GprModel plain(u.s.gpr, world);
  u.s.gpr.ringing = 0.3;
  const GprModel ringing(u.s.gpr, world);
  const double dt = plain.sample_interval_ns();
  const double f = u.s.gpr.center_freq_ghz;
  std::vector<std::vector<float>> diffs;
  for (double x : {0.5, 1.3}) {
    std::vector<float> a(u.s.gpr.samples), b(u.s.gpr.samples);
    plain.Trace({{x, 0.0}, 0.0}, a);
    ringing.Trace({{x, 0.0}, 0.0}, b);
    std::vector<float> d(a.size());
    for (size_t k = 0; k < a.size(); ++k) d[k] = b[k] - a[k];
    diffs.push_back(d);
  }
  const auto rms = [&](double t0, double t1) {
    double sum = 0.0;
    int n = 0;
    for (int k = static_cast<int>(t0 / dt); k < static_cast<int>(t1 / dt); ++k, ++n)
      sum += diffs[0][k] * diffs[0][k];
    return std::sqrt(sum / n);
  };
  const double t0 = u.s.gpr.time_zero_ns;
  EXPECT_EQ(rms(0.0, t0), 0.0);
  const double early = rms(t0 + 1.0 / f, t0 + 2.0 / f), late = rms(t0 + 4.0 / f, t0 + 5.0 / f);
  EXPECT_GT(early, 0.01);
  // Three periods' decay: e^-1 over three periods.
  EXPECT_NEAR(late / early, std::exp(-1.0), 0.05);
  EXPECT_EQ(diffs[0], diffs[1]);
}

// gpr.clutter: scatterers in the slab echo after the surface and before the
// window's end, differ from scan to scan, and scale with the key.
TEST(GprModel, ClutterEchoesFromTheSlabAndScalesWithTheKey) {
  GprSetup u = Bare();
  u.s.deck.slab_thickness_m = 0.2;
  const World plain_world(u.s, {});
  const GprModel plain(u.s.gpr, plain_world);
  std::vector<std::vector<float>> by_level;
  for (double level : {0.5, 1.0}) {
    u.s.gpr.clutter = level;
    const World world(u.s, {});
    ASSERT_EQ(world.scatterers().size(), static_cast<size_t>(std::lround(40.0 * 2.0 * 2.0)));
    const GprModel model(u.s.gpr, world);
    std::vector<float> all;
    for (double x : {0.6, 0.9, 1.2}) {
      std::vector<float> a(u.s.gpr.samples), b(u.s.gpr.samples);
      plain.Trace({{x, 0.0}, 0.0}, a);
      model.Trace({{x, 0.0}, 0.0}, b);
      for (size_t k = 0; k < a.size(); ++k) all.push_back(b[k] - a[k]);
    }
    by_level.push_back(all);
  }
  const int samples = u.s.gpr.samples;
  const double dt = plain.sample_interval_ns();
  const double surface =
      u.s.gpr.time_zero_ns + 2.0 * u.s.gpr.antenna_height_m / kSpeedOfLightMPerNs;
  const double energy_before = [&] {
    double e = 0.0;
    for (int k = 0; k < static_cast<int>((surface - 1.3 / u.s.gpr.center_freq_ghz) / dt); ++k)
      e += by_level[1][k] * by_level[1][k];
    return e;
  }();
  EXPECT_EQ(energy_before, 0.0);
  double e1 = 0.0, e2 = 0.0, cross = 0.0;
  for (size_t k = 0; k < by_level[0].size(); ++k) {
    e1 += by_level[0][k] * by_level[0][k];
    e2 += by_level[1][k] * by_level[1][k];
  }
  EXPECT_GT(e2, 0.0);
  EXPECT_NEAR(std::sqrt(e2 / e1), 2.0, 0.01);
  // Scan 0.6 m and scan 1.2 m see different scatterers.
  for (int k = 0; k < samples; ++k)
    cross += std::abs(by_level[1][k] - by_level[1][2 * samples + k]);
  EXPECT_GT(cross, 0.0);
}

// deck.eps_r_sigma: eps_r varies along the deck with the asked spread around
// its mean, and the slab bottom's echo arrives when the local eps_r says.
TEST(GprModel, PermittivityVariesAlongTheDeckAndMovesTheSlabEcho) {
  GprSetup u = Bare();
  u.s.deck.length_m = 200.0;
  u.s.deck.eps_r_sigma = 0.1;
  u.s.deck.slab_thickness_m = 0.2;
  const World world(u.s, {});
  double sum = 0.0, sum_sq = 0.0, lo_x = 0.0, hi_x = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double x = i * 0.01;
    const double e = world.EpsR(x);
    sum += e;
    sum_sq += e * e;
    if (e < world.EpsR(lo_x)) lo_x = x;
    if (e > world.EpsR(hi_x)) hi_x = x;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, u.s.deck.eps_r, 0.03 * u.s.deck.eps_r);
  EXPECT_NEAR(std::sqrt(sum_sq / n - mean * mean) / mean, 0.1, 0.02);
  const GprModel model(u.s.gpr, world);
  const double dt = model.sample_interval_ns();
  for (double x : {lo_x, hi_x}) {
    std::vector<float> trace(u.s.gpr.samples);
    model.Trace({{x, 0.0}, 0.0}, trace);
    const double expected = u.s.gpr.time_zero_ns +
                            2.0 * u.s.gpr.antenna_height_m / kSpeedOfLightMPerNs +
                            2.0 * 0.2 * std::sqrt(world.EpsR(x)) / kSpeedOfLightMPerNs;
    int best = static_cast<int>((expected - 0.15) / dt);
    for (int k = best; k <= static_cast<int>((expected + 0.15) / dt); ++k)
      if (std::abs(trace[k]) > std::abs(trace[best])) best = k;
    EXPECT_NEAR(best * dt, expected, 1.5 * dt) << "eps_r " << world.EpsR(x);
  }
}

}  // namespace
}  // namespace trisense::sim

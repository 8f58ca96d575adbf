#include "core/gpr/processing.h"

#include <gtest/gtest.h>

#include <cmath>

namespace trisense::core {
namespace {

Bscan Make(int scans, int samples, double dt_ns) {
  Bscan b;
  b.scans = scans;
  b.samples = samples;
  b.dt_ns = dt_ns;
  b.data.assign(static_cast<size_t>(scans) * samples, 0.0f);
  return b;
}

double Pulse(double t, double t0) { return std::exp(-std::pow((t - t0) / 0.2, 2)); }

TEST(Processing, DewowRemovesOffsetAndDriftButKeepsThePulse) {
  Bscan b = Make(3, 800, 0.01);
  for (int s = 0; s < 3; ++s) {
    for (int k = 0; k < 800; ++k)
      b.At(s, k) = static_cast<float>(500.0 + 40.0 * k * 0.01 + 100.0 * Pulse(k * 0.01, 4.0));
  }
  Dewow(b, 2.0);
  double mean = 0.0;
  for (int k = 150; k < 250; ++k) mean += b.At(1, k) / 100.0;
  EXPECT_NEAR(mean, 0.0, 1.0);     // the 500 offset and the drift are gone away from the pulse
  EXPECT_GT(b.At(1, 400), 60.0f);  // the pulse stays
}

TEST(Processing, BackgroundRemovalLeavesOnlyWhatDiffers) {
  Bscan b = Make(10, 100, 0.1);
  for (int s = 0; s < 10; ++s) {
    for (int k = 0; k < 100; ++k)
      b.At(s, k) = static_cast<float>(std::sin(0.3 * k) * 50.0 + (s == 4 && k == 60 ? 90.0 : 0.0));
  }
  RemoveBackground(b);
  for (int s = 0; s < 10; ++s) {
    for (int k = 0; k < 100; ++k) {
      const double expected = (s == 4 && k == 60 ? 90.0 : 0.0) - (k == 60 ? 9.0 : 0.0);
      EXPECT_NEAR(b.At(s, k), expected, 1e-3);
    }
  }
}

TEST(Processing, RunningBackgroundFollowsSlowChanges) {
  Bscan b = Make(200, 10, 0.1);
  for (int s = 0; s < 200; ++s) {
    for (int k = 0; k < 10; ++k)
      b.At(s, k) = static_cast<float>(s * 0.5);  // a slowly growing level
  }
  RemoveBackground(b, 21);
  EXPECT_NEAR(b.At(100, 3), 0.0, 1e-3);
}

TEST(Processing, TpowMultipliesByPowerOfTime) {
  Bscan b = Make(1, 100, 0.1);
  for (int k = 0; k < 100; ++k) b.At(0, k) = 1.0f;
  GainTpow(b, 2.0);
  const double t_ref = 100 * 0.1;
  EXPECT_NEAR(b.At(0, 50), std::pow(5.0 / t_ref, 2), 1e-6);
  EXPECT_NEAR(b.At(0, 99), std::pow(9.9 / t_ref, 2), 1e-6);
}

TEST(Processing, AgcEqualisesAmplitude) {
  Bscan b = Make(1, 2000, 0.01);
  for (int k = 0; k < 2000; ++k)
    b.At(0, k) = static_cast<float>(std::sin(k * 0.5) * (k < 1000 ? 1000.0 : 10.0));
  GainAgc(b, 2.0);
  double early = 0.0, late = 0.0;
  for (int k = 300; k < 700; ++k) early += b.At(0, k) * b.At(0, k) / 400.0;
  for (int k = 1300; k < 1700; ++k) late += b.At(0, k) * b.At(0, k) / 400.0;
  EXPECT_NEAR(std::sqrt(early), 1.0, 0.05);
  EXPECT_NEAR(std::sqrt(late), 1.0, 0.05);
}

TEST(Processing, TimeZeroFindsTheDirectWave) {
  Bscan b = Make(4, 512, 0.02);
  for (int s = 0; s < 4; ++s) {
    for (int k = 0; k < 512; ++k)
      b.At(s, k) =
          static_cast<float>(30000.0 * Pulse(k * 0.02, 2.0) + 5000.0 * Pulse(k * 0.02, 6.0));
  }
  const int zero = FindTimeZero(b);
  EXPECT_NEAR(zero, 100, 1);
  ApplyTimeZero(b, zero);
  EXPECT_EQ(b.samples, 512 - zero);
  EXPECT_GT(b.At(0, 0), 29000.0f);
}

TEST(Processing, ToBscanClearsTheTraceWords) {
  DztFile f;
  DztHeader h;
  h.rh_nsamp = 8;
  h.rhf_range = 8.0f;
  f.headers = {h};
  Radargram r;
  r.samples = 8;
  r.scans = 2;
  r.data = {5, 6, 7, 8, 9, 10, 11, 12, 1, 2, 3, 4, 5, 6, 7, 8};
  f.channels = {r};
  const Bscan b = ToBscan(f);
  EXPECT_EQ(b.At(0, 0), 0.0f);
  EXPECT_EQ(b.At(1, 1), 0.0f);
  EXPECT_EQ(b.At(1, 2), 3.0f);
  EXPECT_DOUBLE_EQ(b.dt_ns, 1.0);
}

}  // namespace
}  // namespace trisense::core

// Eqs. (3)-(5) on a known speed profile: a cart at v(t) = 0.5 + 0.3 sin(t)
// m/s along a straight line, filmed at 10 Hz, with the first TSSM between
// two frames. Each frame's encoder reading is l_0 plus the distance
// travelled since the TSSM, x(t_k) - x(t_p), and its scan that times the
// scans per metre.
#include "core/sync/sync.h"

#include <gtest/gtest.h>

#include <cmath>

namespace trisense::core {
namespace {

using Eigen::Vector3d;

double Travelled(double t) { return 0.5 * t + 0.3 * (1.0 - std::cos(t)); }  // integral of v

TEST(SyncFrames, KnownSpeedProfile) {
  const Vector3d direction = Vector3d(1, -2, 2) / 3.0;
  const double fps = 10.0, spm = 390.0, l0 = 7.5, t_p = 1.234;
  std::vector<Vector3d> g;
  for (int k = 0; k < 60; ++k) g.push_back(Travelled(k / fps) * direction);
  // The TSSM between frames 12 and 13, at the fraction of the distance there.
  Tssm first;
  first.p = 1;
  first.crossing.k = 12;
  first.crossing.fraction = (Travelled(t_p) - Travelled(1.2)) / (Travelled(1.3) - Travelled(1.2));
  first.crossing.entering = true;
  first.l_m = l0;
  first.scan = l0 * spm;
  Tssm later = first;  // later TSSMs do not move the readings
  later.p = 2;
  later.crossing.k = 40;
  later.l_m = 99.0;
  const FrameSync sync = SyncFrames({first, later}, g, spm);
  ASSERT_EQ(sync.l_m.size(), g.size());
  for (size_t k = 0; k < g.size(); ++k) {
    const double expected = l0 + Travelled(k / fps) - Travelled(t_p);
    EXPECT_NEAR(sync.l_m[k], expected, 1e-12) << "frame " << k;
    EXPECT_NEAR(sync.scan[k], expected * spm, 1e-9) << "frame " << k;
  }
  // The scans advance with the speed: a frame interval at 0.8 m/s spans
  // about four times the scans of one at 0.2 m/s.
  const double fast = sync.scan[16] - sync.scan[15];  // t = 1.55 s, v = 0.80 m/s
  const double slow = sync.scan[48] - sync.scan[47];  // t = 4.75 s, v = 0.20 m/s
  EXPECT_NEAR(fast / slow, (0.5 + 0.3 * std::sin(1.55)) / (0.5 + 0.3 * std::sin(4.75)), 0.05);
}

// A track made metric while the encoder reads kappa metres for each true one
// (eq. (10) with the plate size): the readings advance kappa times the track.
TEST(SyncFrames, EncoderScaleStretchesTheReadings) {
  std::vector<Vector3d> g;
  for (int k = 0; k < 20; ++k) g.push_back(Vector3d(0.05 * k, 0.0, 0.0));
  Tssm first;
  first.crossing.k = 4;
  first.crossing.fraction = 0.5;
  first.l_m = 2.0;
  const double kappa = 1.03, spm = 390.0;
  const FrameSync sync = SyncFrames({first}, g, spm, kappa);
  for (size_t k = 0; k < g.size(); ++k) {
    const double expected = 2.0 + kappa * (0.05 * k - 0.225);
    EXPECT_NEAR(sync.l_m[k], expected, 1e-12) << "frame " << k;
    EXPECT_NEAR(sync.scan[k], expected * spm, 1e-9) << "frame " << k;
  }
}

TEST(SyncFrames, NothingToSyncWithoutATssm) {
  const std::vector<Vector3d> g = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_TRUE(SyncFrames({}, g, 390.0).l_m.empty());
}

}  // namespace
}  // namespace trisense::core

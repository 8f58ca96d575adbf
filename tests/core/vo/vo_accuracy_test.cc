// The VO accuracy of issue 4 over seeds (slow): straight_line on seeds 1-5
// and paper_bridge on 2-6; prints the table. Each seed's bounds (tracked,
// ATE, pass scale) are asserted by CheckVoAccuracy. CI checks the same
// bounds on straight_line, paper_bridge seed 1 and long_deck
// (core/vo/visual_odometry).
#include <gtest/gtest.h>

#include <cstdio>

#include "tests/core/vo/vo_scoring.h"

namespace trisense::core {
namespace {

void Check(const std::string& scenario, int seed, double min_tracked, double max_ate_fraction) {
  const testing::VoAccuracy a =
      testing::CheckVoAccuracy(scenario, seed, min_tracked, max_ate_fraction);
  const testing::VoScore& s = a.score;
  std::printf("| %s | %d | %.1f | %.4f | %.3f | %+.3f | %d | %.1f |\n", scenario.c_str(), seed,
              100 * s.tracked_fraction, s.ate_rmse_m, 100 * s.ate_rmse_m / s.path_m,
              a.last_vs_first_pct, a.keyframes, a.frames_per_s);
}

TEST(VoAccuracy, StraightLineAndPaperBridgeOverFiveSeeds) {
  std::printf(
      "| scenario | seed | tracked %% | ATE m | ATE %% of path | last/first pass scale %% | "
      "keyframes | VO fps |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (int seed = 1; seed <= 5; ++seed) Check("straight_line", seed, 0.99, 0.005);
  for (int seed = 2; seed <= 6; ++seed) Check("paper_bridge", seed, 0.99, 0.005);
}

}  // namespace
}  // namespace trisense::core

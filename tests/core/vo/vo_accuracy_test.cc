// The VO accuracy of issue 4 over seeds (slow): straight_line and
// paper_bridge on five seeds each, long_deck on one; prints the table.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "core/vo/vo_dataset.h"
#include "tests/core/vo/vo_scoring.h"
#include "tests/sim/dataset/simulated.h"

namespace trisense::core {
namespace {

void Check(const std::string& scenario, int seed, double min_tracked, double max_ate_fraction) {
  cv::setNumThreads(1);
  const auto run = sim::SimulateOnce(scenario, scenario + "_" + std::to_string(seed), 0,
                                     {{"seed", std::to_string(seed)}});
  const Expected<VoResult> r = RunVisualOdometry(run / "dataset", VoOptions());
  ASSERT_TRUE(r.ok()) << r.status().message();
  const testing::VoScore s = testing::Score(*r, ReadTum(run / "truth/camera_poses.tum").value());
  const double last_vs_first =
      s.pass_scale.size() > 1 ? 100 * (s.pass_scale.back() / s.pass_scale.front() - 1) : 0.0;
  std::printf("| %s | %d | %.1f | %.4f | %.3f | %+.3f | %d | %.1f |\n", scenario.c_str(), seed,
              100 * s.tracked_fraction, s.ate_rmse_m, 100 * s.ate_rmse_m / s.path_m, last_vs_first,
              r->stats.keyframes, r->stats.frames / r->stats.wall_s);
  EXPECT_GE(s.tracked_fraction, min_tracked);
  EXPECT_LE(s.ate_rmse_m, max_ate_fraction * s.path_m);
  EXPECT_LT(std::abs(last_vs_first), 2.0);
  sim::RemoveSimulated(scenario + "_" + std::to_string(seed));
}

TEST(VoAccuracy, StraightLineAndPaperBridgeOverFiveSeedsAndLongDeck) {
  std::printf(
      "| scenario | seed | tracked %% | ATE m | ATE %% of path | last/first pass scale %% | "
      "keyframes | VO fps |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (int seed = 1; seed <= 5; ++seed) Check("straight_line", seed, 0.99, 0.005);
  for (int seed = 1; seed <= 5; ++seed) Check("paper_bridge", seed, 0.99, 0.005);
  Check("long_deck", 1, 0.98, 0.01);
}

}  // namespace
}  // namespace trisense::core

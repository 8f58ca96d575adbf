// The fusion as stages (core/fusion/pipeline.h): a caller sees the typed
// state after each stage in DESIGN.md section 4's order, and can stop the
// fusion there; fusion.json then says it was stopped, and after which stage.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/fusion/fusion_run.h"
#include "core/fusion/pipeline.h"
#include "core/io/file_util.h"
#include "tests/sim/dataset/simulated.h"

namespace trisense::core {
namespace {

namespace fs = std::filesystem;

TEST(FusionStages, ACallerSeesEachStageInOrderAndCanStopAfterAny) {
  const fs::path run = sim::SimulateOnce("straight_line", "fusion_stages", 0);
  const fs::path out = testing::TempDir("fusion_stages_out");
  std::vector<std::string> seen;
  size_t bars = 0, sightings_frames = 0;
  const Expected<FusionSummary> summary =
      Fuse(run / "dataset", out, FusionOptions(), {}, [&](const char* stage, FusionRun& r) {
        seen.push_back(stage);
        if (seen.back() == "vo") sightings_frames = r.s.track.frame.size();
        if (seen.back() == "gpr_events") bars = r.s.events.bars.size();
        return seen.back() != "gpr_events";
      });
  ASSERT_TRUE(summary.ok()) << summary.status().message();
  EXPECT_EQ(seen, (std::vector<std::string>{"vo", "gpr_events"}));
  EXPECT_GT(sightings_frames, 20u);  // the VO's track, posed frames
  EXPECT_EQ(bars, 2u);               // straight_line's two plates
  EXPECT_FALSE(summary->ok);
  EXPECT_EQ(summary->stopped_after, "gpr_events");
  const nlohmann::json fusion =
      nlohmann::json::parse(ReadTextFile(out / "fused/fusion.json").value());
  EXPECT_EQ(fusion["status"], "stopped");
  EXPECT_EQ(fusion["stopped_after"], "gpr_events");
  EXPECT_EQ(fusion["reason"], "stopped after gpr_events");
  EXPECT_TRUE(fusion["stages"].contains("gpr_events"));
  EXPECT_FALSE(fusion["stages"].contains("image_edges"));
}

}  // namespace
}  // namespace trisense::core

#pragma once
// The deck plans (RUN_DIR/map/, core/plans) against the truth (DESIGN.md
// section 5, "Deck plans"). The plan frame P is carried into the deck frame
// D by the alignment the metrics use (the georeferenced scans, SE(3)).
//   - The surface: the true deck texture rendered orthographically at the
//     mosaic's spacing with the simulator's world; each tile's displacement
//     from it by phase correlation: median, p95, the share of tiles matched.
//   - The GPR plan: each pick against the top mat's transverse bars under
//     its lane: the along-track and depth errors, the bars found, the
//     spurious picks.
//   - Coverage: the share of the deck's area in each plan, and of its width.

#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/io/status.h"

namespace trisense::eval {

// A pick within this of a bar (along the track) finds it; farther, it is spurious.
inline constexpr double kPickMatchM = 0.05;
// Tiles of this many mosaic pixels a side are matched against the truth.
inline constexpr int kScoreTilePx = 128;

// The scores of RUN_DIR/map/ (needs RUN_DIR/truth/ and scenario.resolved.yaml):
// an object whose keys are metrics.json's map_* metrics.
core::Expected<nlohmann::ordered_json> ScorePlans(const std::filesystem::path& run_dir);

// One figure of those scores: `key`'s number, or its statistic `stat`
// ("median", "p95"); NaN where the scores lack it.
double PlanScore(const nlohmann::ordered_json& scores, const char* key, const char* stat = nullptr);

}  // namespace trisense::eval

#pragma once
// `trisense report DIR`: DIR/report/index.html with its PNG figures beside
// it, for a study folder (study.json: distributions, error and success
// against each swept or varied key, failure reasons, a representative trial)
// or a run folder (metrics.json: the paper's Table I beside ours, the stages,
// the trajectory and the radargram). Offline: the plotting library (uPlot,
// from npm at build time) is written beside the page; no URL is fetched.

#include <filesystem>

#include "core/io/status.h"

namespace trisense::eval {

// Returns the path of index.html.
core::Expected<std::filesystem::path> WriteReport(const std::filesystem::path& dir);

}  // namespace trisense::eval

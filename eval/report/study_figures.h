#pragma once
// The report's figures: from one run folder (trajectory top view, radargram
// with the fused TSSMs, where along the track the georeferenced scans err)
// and from a study's trials (error distributions, error and success against
// each swept or varied key, failure reasons).

#include <filesystem>
#include <string>
#include <vector>

#include "core/io/image.h"
#include "core/io/status.h"
#include "eval/study/trial_log.h"

namespace trisense::eval {

// Top view in the deck frame: the true GPR track, the fused scans after the
// SE(3) alignment the metrics use, and the VO camera track after a Sim(3)
// alignment to the true camera. `scan_error` gets (l_m, |error| m) per scan.
core::Expected<core::ImageRgb8> TrajectoryFigure(
    const std::filesystem::path& run_dir, std::vector<std::pair<double, double>>* scan_error);
// The processed radargram with the fused TSSMs marked.
core::Expected<core::ImageRgb8> RadargramFigure(const std::filesystem::path& run_dir);

// e_tri_pct against e_wheel_pct over the trials (histograms).
core::ImageRgb8 ErrorDistributionFigure(const std::vector<TrialRecord>& records);
// Median and p5-p95 band of e_tri_pct (and the wheel's median) against the
// value of `key` in each trial; or the success rate when `success`.
core::ImageRgb8 KeyFigure(const std::vector<TrialRecord>& records, const std::string& key,
                          bool success);
// Trials per outcome: ok and each failure reason.
core::ImageRgb8 OutcomeFigure(const std::vector<TrialRecord>& records);

}  // namespace trisense::eval

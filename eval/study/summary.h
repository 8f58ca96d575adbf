#pragma once
// summary.json and summary.md of a study (DESIGN.md section 3): per cell and
// metric the median, mean, p95 and max (and min, rmse) over every finished
// trial, the success rate and the failure reasons with their counts. A metric
// that a trial lacks (a failed trial has no e_tri) counts as +inf, so failures
// move the quantiles instead of vanishing from them.

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/study/trial_log.h"

namespace trisense::eval {

// The numbers of a trial's metrics, nested objects flattened one level
// ("ate_gpr_m.rmse"), with the trial's wall_s and rss_mb.
std::map<std::string, double> FlatMetrics(const TrialRecord& record);

// `cell_labels[c]` names cell c; `total_trials` is what the study plans.
nlohmann::ordered_json BuildSummary(const std::vector<TrialRecord>& records,
                                    const std::vector<std::string>& cell_labels, int total_trials);
std::string SummaryMarkdown(const nlohmann::ordered_json& summary);

// A summary number: a JSON number, or the string "inf" (JSON has no infinity).
nlohmann::ordered_json SummaryNumber(double value);
double ReadSummaryNumber(const nlohmann::ordered_json& value);

}  // namespace trisense::eval

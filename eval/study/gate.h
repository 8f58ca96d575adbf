#pragma once
// `trisense gate`: bounds on a study's summary (`e_tri_pct.p95 <= 0.9`,
// `success_rate >= 0.99`), each checked in every cell, with a verdict as
// JUnit XML (one testcase per bound and cell, <failure> with the measured
// value) and as Markdown for a CI job summary.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/io/status.h"

namespace trisense::eval {

// `metric.stat <= value` (max) or `>= value` (min). `metric.stat` is a
// summary statistic (min, median, mean, p95, max, rmse) of a metric, or
// `success_rate`.
struct GateBound {
  std::string name;
  bool is_max = true;
  double value = 0.0;
  std::string origin;  // "--max", "--min" or "gates: in the scenario"
};
// Parses the argument of --max or --min: "metric.stat=value".
core::Expected<GateBound> ParseGateBound(const std::string& argument, bool is_max);
// The bounds of the scenario's `gates:` block, as study.json records them.
std::vector<GateBound> StudyGateBounds(const nlohmann::ordered_json& study);

struct GateCase {
  GateBound bound;
  std::string cell;
  double measured = 0.0;
  bool passed = false;
};

// Checks every bound in every cell; a bound that names no statistic of the
// summary is an error (exit 2 in the CLI).
core::Expected<std::vector<GateCase>> EvaluateGate(const nlohmann::ordered_json& summary,
                                                   const std::vector<GateBound>& bounds);
std::string GateJunitXml(const std::vector<GateCase>& cases);
std::string GateMarkdown(const std::vector<GateCase>& cases);

}  // namespace trisense::eval

#pragma once
// A list's statistics as metrics.json holds them: {rmse, mean, median, p95,
// max}, or null for an empty list.

#include <vector>

#include <nlohmann/json.hpp>

namespace trisense::eval {

nlohmann::ordered_json SummaryJson(const std::vector<double>& values);

}  // namespace trisense::eval

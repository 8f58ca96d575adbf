#pragma once
// The summaries of metrics.json and every study, by the project's one
// quantile (core/stats/order_statistics.h: type 7, +inf a value like any
// other, NaN as +inf).

#include <vector>

#include "core/stats/order_statistics.h"

namespace trisense::eval {

using core::Quantile;

// Median, mean, p95, max (and min, rmse) of a list: the rows of a summary.
struct Stats {
  int n = 0;
  double min = 0, median = 0, mean = 0, p95 = 0, max = 0, rmse = 0;
};
// Stats of a non-empty list (NaN counts as +inf, as in Quantile).
Stats Summarize(const std::vector<double>& values);

}  // namespace trisense::eval

#pragma once
// The one quantile definition of metrics.json and every study summary:
// linear interpolation between order statistics (Hyndman and Fan's type 7,
// numpy's default). +inf is a value like any other, so a failed trial, whose
// error is +inf, moves a median or a p95 instead of vanishing from it. NaN
// counts as +inf.

#include <vector>

namespace trisense::eval {

// The q-quantile (q in [0, 1]) of `values`; NaN for an empty list.
double Quantile(std::vector<double> values, double q);

// Median, mean, p95, max (and min, rmse) of a list: the rows of a summary.
struct Stats {
  int n = 0;
  double min = 0, median = 0, mean = 0, p95 = 0, max = 0, rmse = 0;
};
// Stats of a non-empty list (NaN counts as +inf, as in Quantile).
Stats Summarize(const std::vector<double>& values);

}  // namespace trisense::eval

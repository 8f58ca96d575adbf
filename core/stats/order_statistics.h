#pragma once
// The order statistics of the whole project, defined once.
//
// Median: the element of rank floor(n / 2) of the sorted list (the upper
// median of an even count), with no interpolation: the fusion's robust
// centres (a scene's depth, a plane's height, a floor level) are a value the
// data holds. 0 for an empty list.
//
// Quantile: linear interpolation between order statistics (Hyndman and Fan's
// type 7, numpy's default), for metrics.json and every study summary. +inf is
// a value like any other, so a failed trial, whose error is +inf, moves a
// median or a p95 instead of vanishing from it. NaN counts as +inf.

#include <vector>

namespace trisense::core {

double Median(std::vector<double> values);

// The q-quantile (q in [0, 1]) of `values`; NaN for an empty list.
double Quantile(std::vector<double> values, double q);

}  // namespace trisense::core

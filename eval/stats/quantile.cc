#include "eval/stats/quantile.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/io/check.h"

namespace trisense::eval {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void NanToInf(std::vector<double>& v) {
  for (double& x : v) {
    if (std::isnan(x)) x = kInf;
  }
}

}  // namespace

Stats Summarize(const std::vector<double>& values) {
  TS_CHECK(!values.empty()) << "Summarize of an empty list";
  std::vector<double> v = values;
  NanToInf(v);
  Stats s;
  s.n = static_cast<int>(v.size());
  double sum = 0.0, sq = 0.0;
  for (double x : v) {
    sum += x;
    sq += x * x;
  }
  s.mean = sum / s.n;
  s.rmse = std::sqrt(sq / s.n);
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  s.median = Quantile(v, 0.5);
  s.p95 = Quantile(v, 0.95);
  return s;
}

}  // namespace trisense::eval

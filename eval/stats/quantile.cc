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

double Quantile(std::vector<double> v, double q) {
  TS_CHECK(q >= 0.0 && q <= 1.0) << "quantile " << q << " outside [0, 1]";
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  NanToInf(v);
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(v.size() - 1, lo + 1);
  const double fraction = pos - static_cast<double>(lo);
  // Written so that an infinite neighbour gives +inf, never inf - inf.
  if (fraction == 0.0 || v[hi] == v[lo]) return v[lo];
  if (std::isinf(v[hi])) return kInf;
  return v[lo] + fraction * (v[hi] - v[lo]);
}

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

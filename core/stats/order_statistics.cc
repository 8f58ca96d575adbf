#include "core/stats/order_statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/io/check.h"

namespace trisense::core {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

double Quantile(std::vector<double> v, double q) {
  TS_CHECK(q >= 0.0 && q <= 1.0) << "quantile " << q << " outside [0, 1]";
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  for (double& x : v) {
    if (std::isnan(x)) x = kInf;
  }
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

}  // namespace trisense::core

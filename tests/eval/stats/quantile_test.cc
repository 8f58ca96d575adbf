// The one quantile of metrics.json and every summary: numpy's default
// (linear interpolation, type 7) on finite data, and +inf for failed trials
// moving the quantiles instead of vanishing.
#include "eval/stats/quantile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace trisense::eval {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Quantile, MatchesLinearInterpolationOfOrderStatistics) {
  // numpy.quantile([7, 1, 3, 9, 5], q) for q = 0, 0.25, 0.5, 0.9, 1.
  const std::vector<double> v = {7, 1, 3, 9, 5};
  EXPECT_DOUBLE_EQ(Quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.25), 3.0);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.5), 5.0);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.9), 8.2);
  EXPECT_DOUBLE_EQ(Quantile(v, 1.0), 9.0);
  EXPECT_DOUBLE_EQ(Quantile({1, 2, 3, 4}, 0.5), 2.5);
  EXPECT_TRUE(std::isnan(Quantile({}, 0.5)));
}

TEST(Quantile, AFailedTrialIsInfinityNotDropped) {
  // Two good trials and a failed one: the median is the larger good value,
  // where dropping the failure would give their mean.
  const std::vector<double> v = {0.4, kInf, 0.6};
  EXPECT_DOUBLE_EQ(Quantile(v, 0.5), 0.6);
  EXPECT_EQ(Quantile(v, 0.95), kInf);
  EXPECT_EQ(Quantile({0.4, std::nan(""), 0.6}, 0.95), kInf);  // NaN counts as +inf
  const Stats s = Summarize(v);
  EXPECT_EQ(s.n, 3);
  EXPECT_EQ(s.mean, kInf);
  EXPECT_EQ(s.max, kInf);
  EXPECT_DOUBLE_EQ(s.min, 0.4);
}

TEST(Quantile, SummaryOfFiniteValues) {
  const Stats s = Summarize({3.0, 4.0});
  EXPECT_DOUBLE_EQ(s.mean, 3.5);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(12.5));
  EXPECT_DOUBLE_EQ(s.median, 3.5);
  EXPECT_DOUBLE_EQ(s.p95, 3.95);
}

}  // namespace
}  // namespace trisense::eval

#include "core/stats/order_statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace trisense::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Median, AValueTheDataHoldsTheUpperOfAnEvenCount) {
  EXPECT_EQ(Median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(Median({4.0, 1.0, 3.0, 2.0}), 3.0);  // rank 2 of 0..3, no interpolation
  EXPECT_EQ(Median({-1.5}), -1.5);
  EXPECT_EQ(Median({}), 0.0);
}

TEST(Quantile, TypeSevenWithInfinityAsAValue) {
  EXPECT_DOUBLE_EQ(Quantile({1.0, 2.0, 3.0, 4.0}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Quantile({1.0, 2.0, 3.0, 4.0}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Quantile({1.0, 2.0, 3.0, 4.0}, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(Quantile({0.0, 10.0}, 0.95), 9.5);
  // A failed trial (+inf, or NaN) moves the quantiles above it.
  EXPECT_EQ(Quantile({1.0, 2.0, kInf}, 0.95), kInf);
  EXPECT_EQ(Quantile({1.0, 2.0, std::nan("")}, 1.0), kInf);
  EXPECT_DOUBLE_EQ(Quantile({1.0, 2.0, kInf}, 0.5), 2.0);
  EXPECT_TRUE(std::isnan(Quantile({}, 0.5)));
}

}  // namespace
}  // namespace trisense::core

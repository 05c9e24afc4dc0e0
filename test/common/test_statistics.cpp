#include <gtest/gtest.h>

#include "humanoid_mldof/common/format.h"
#include "humanoid_mldof/common/statistics.h"

using humanoid_mldof::common::formatNumber;
using humanoid_mldof::common::median;
using humanoid_mldof::common::quantile;

TEST(Statistics, MedianOfAnOddCountIsTheMiddleValue) {
  EXPECT_DOUBLE_EQ(median({5.0, 1.0, 3.0}), 3.0);
}

// The convention every tool shares: an even count's median is the mean of the two middle values.
TEST(Statistics, MedianOfAnEvenCountIsTheMeanOfTheMiddlePair) {
  EXPECT_DOUBLE_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_DOUBLE_EQ(median({10.0, 20.0}), 15.0);
}

TEST(Statistics, QuantilesInterpolateBetweenOrderStatistics) {
  const std::vector<double> s = {0.0, 10.0, 20.0, 30.0, 40.0};
  EXPECT_DOUBLE_EQ(quantile(s, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(quantile(s, 0.25), 10.0);
  EXPECT_DOUBLE_EQ(quantile(s, 0.3), 12.0);
  EXPECT_DOUBLE_EQ(quantile(s, 1.0), 40.0);
  EXPECT_DOUBLE_EQ(quantile(s, 2.0), 40.0);  // p is clamped
  EXPECT_DOUBLE_EQ(quantile({7.0}, 0.75), 7.0);
}

TEST(Statistics, AnEmptySampleGivesZero) {
  EXPECT_EQ(median({}), 0.0);
  EXPECT_EQ(quantile({}, 0.9), 0.0);
}

TEST(Format, NumbersUseSixSignificantDigits) {
  EXPECT_EQ(formatNumber(0.05), "0.05");
  EXPECT_EQ(formatNumber(1234567.0), "1.23457e+06");
  EXPECT_EQ(formatNumber(-2.0), "-2");
}

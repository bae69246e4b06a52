#include "visual_collision_learning/evaluation/error_statistics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ev = visual_collision_learning::evaluation;

TEST(ErrorStatistics, UpperMedianAndNearestRankPercentile) {
  EXPECT_EQ(ev::upperMedian({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(ev::upperMedian({4.0, 1.0, 3.0, 2.0}), 3.0);  // even n: the upper of 2 and 3
  // 10 values 1..10: p90 is sorted[min(9, floor(9.0))] = 10; p50 is sorted[5] = 6, the upper median.
  const std::vector<double> ten{10, 9, 8, 7, 6, 5, 4, 3, 2, 1};
  EXPECT_EQ(ev::percentile(ten, 0.9), 10.0);
  EXPECT_EQ(ev::percentile(ten, 0.5), 6.0);
  EXPECT_EQ(ev::percentile({0.3, 0.1}, 0.9), 0.3);  // floor(1.8) = 1
  EXPECT_EQ(ev::percentile({0.3}, 0.0), 0.3);
  EXPECT_TRUE(std::isnan(ev::upperMedian({})));
  EXPECT_TRUE(std::isnan(ev::percentile({}, 0.9)));
}

TEST(ErrorStatistics, RateAndSummary) {
  EXPECT_EQ(ev::rate(1, 4), 0.25);
  EXPECT_TRUE(std::isnan(ev::rate(0, 0)));
  const ev::ErrorSummary s = ev::summarize({0.5, 0.1, 0.2});
  EXPECT_EQ(s.count, 3);
  EXPECT_EQ(s.median, 0.2);
  EXPECT_EQ(s.p90, 0.5);  // floor(2.7) = 2
  const ev::ErrorSummary none = ev::summarize({});
  EXPECT_EQ(none.count, 0);
  EXPECT_TRUE(std::isnan(none.median));
  EXPECT_TRUE(std::isnan(none.p90));
}

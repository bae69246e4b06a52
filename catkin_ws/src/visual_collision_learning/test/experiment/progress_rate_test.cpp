#include "visual_collision_learning/experiment/progress_rate.h"

#include <gtest/gtest.h>

namespace visual_collision_learning {
namespace experiment {
namespace {

struct FakeClock {
  double now = 100.0;
  ProgressRate::Clock clock() {
    return [this] { return now; };
  }
};

TEST(ProgressRate, SaysNothingBeforeTheFirstItem) {
  FakeClock c;
  ProgressRate rate(c.clock());
  EXPECT_EQ(rate.suffix(0, 10), "");
  c.now += 5.0;
  EXPECT_EQ(rate.suffix(0, 10), "");
}

TEST(ProgressRate, RateAndTimeLeftFromTheMeanPace) {
  FakeClock c;
  ProgressRate rate(c.clock());
  c.now += 10.0;  // 20 of 116 in 10 s: 2/s, 96 left -> 48 s
  EXPECT_EQ(rate.suffix(20, 116), ", 2.0/s, 48 s left");
  c.now += 0.5;  // 21 in 10.5 s: 2/s, 95 left -> 47.5 s, rounded up
  EXPECT_EQ(rate.suffix(21, 116), ", 2.0/s, 48 s left");
}

TEST(ProgressRate, MinutesForLongRemainders) {
  FakeClock c;
  ProgressRate rate(c.clock());
  c.now += 100.0;  // 10 of 1000 in 100 s: 0.1/s, 990 left -> 9900 s = 165 min
  EXPECT_EQ(rate.suffix(10, 1000), ", 0.1/s, 165 min left");
}

TEST(ProgressRate, RateAloneWhenDone) {
  FakeClock c;
  ProgressRate rate(c.clock());
  c.now += 4.0;
  EXPECT_EQ(rate.suffix(8, 8), ", 2.0/s");
  EXPECT_EQ(rate.suffix(10, 8), ", 2.5/s");
}

TEST(ProgressRate, NoDivisionByAZeroElapsedTime) {
  FakeClock c;
  ProgressRate rate(c.clock());
  EXPECT_EQ(rate.suffix(3, 10), "");  // the clock has not moved
}

}  // namespace
}  // namespace experiment
}  // namespace visual_collision_learning

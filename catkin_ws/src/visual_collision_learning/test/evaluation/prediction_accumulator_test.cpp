#include "visual_collision_learning/evaluation/prediction_accumulator.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ev = visual_collision_learning::evaluation;

TEST(PredictionAccumulator, RelativeErrorsOfTheEstimatorsOwnPredictions) {
  const double nan = std::nan("");
  ev::PredictionAccumulator acc;
  // |(0.5, 0)| / |(3, 4)| = 0.1 batch, |(0, 1)| / 5 = 0.2 online.
  acc.addPrediction(1, {Eigen::Vector2d(3, 4), Eigen::Vector2d(3.5, 4), Eigen::Vector2d(3, 5)});
  // |(0, 2)| / 10 = 0.2 batch; no online prediction.
  acc.addPrediction(2, {Eigen::Vector2d(0, 10), Eigen::Vector2d(0, 12), Eigen::Vector2d(nan, nan)});
  acc.addPrediction(3, {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1), Eigen::Vector2d(1, 1)});  // nothing seen
  acc.addPrediction(4, {Eigen::Vector2d(1, 0), Eigen::Vector2d(9, 0), Eigen::Vector2d(9, 0)});  // not held out
  for (std::uint32_t id : {1u, 2u, 3u}) acc.addProbe(id);
  const ev::PredictionErrors e = acc.evaluate();
  EXPECT_EQ(e.batch_count, 2);
  EXPECT_DOUBLE_EQ(e.batch_median, 0.2);  // upper median of {0.1, 0.2}
  EXPECT_EQ(e.online_count, 1);
  EXPECT_DOUBLE_EQ(e.online_median, 0.2);
}

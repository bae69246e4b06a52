#include "visual_collision_learning/evaluation/collision_detection_accumulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace ev = visual_collision_learning::evaluation;

// Six test images, contact within 1 cm. Truth: ids 1 (0.0 m), 2 (0.008 m) collide; 3 (0.02), 4 (0.3), 5 (0.011),
// 6 (0.05) do not. "paper" says collision on 1, 3, 5; "consistent" on 1, 2 and has no verdict on 6.
// Image 7 has no ground truth.
TEST(CollisionDetectionAccumulator, Table1ByHand) {
  ev::CollisionDetectionAccumulator acc(0.01);
  for (std::uint32_t id = 1; id <= 7; ++id) acc.addImage(id);
  const double d[] = {0.0, 0.008, 0.02, 0.3, 0.011, 0.05};
  for (std::uint32_t id = 1; id <= 6; ++id) acc.addTruth(id, d[id - 1]);
  for (std::uint32_t id = 1; id <= 7; ++id) acc.addVerdict("paper", id, id == 1 || id == 3 || id == 5);
  for (std::uint32_t id = 1; id <= 5; ++id) acc.addVerdict("consistent", id, id <= 2);
  acc.addTruth(99, 0.0);  // not a test image: never scored
  const auto paper = acc.table("paper");
  EXPECT_EQ(paper.images, 6);
  EXPECT_EQ(paper.collision_images, 2);
  EXPECT_EQ(paper.tp, 1);
  EXPECT_EQ(paper.fn, 1);
  EXPECT_EQ(paper.fp, 2);
  EXPECT_EQ(paper.tn, 2);
  EXPECT_DOUBLE_EQ(paper.tpr(), 0.5);
  EXPECT_DOUBLE_EQ(paper.fpr(), 0.5);
  EXPECT_EQ(paper.no_truth, 1);
  EXPECT_EQ(paper.missing, 0);
  const auto ours = acc.table("consistent");
  EXPECT_EQ(ours.tp, 2);
  EXPECT_EQ(ours.fp, 0);
  EXPECT_EQ(ours.tn, 4);  // image 6 had no verdict: counted as "no collision", and as missing
  EXPECT_EQ(ours.missing, 1);
  EXPECT_DOUBLE_EQ(ours.tpr(), 1.0);
  EXPECT_DOUBLE_EQ(ours.fpr(), 0.0);
  const std::string json = acc.block("consistent").dump();
  EXPECT_NE(json.find("\"recognizer\": \"consistent\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"by_recognizer\""), std::string::npos);
  EXPECT_NE(json.find("\"contact_distance_m\": 0.01"), std::string::npos) << json;
}

TEST(CollisionDetectionAccumulator, AMissingVerdictCountsAgainstARecogniserThatNeverSpoke) {
  ev::CollisionDetectionAccumulator acc(0.01);
  acc.addImage(1);
  acc.addTruth(1, 0.0);
  const auto t = acc.table("paper");
  EXPECT_EQ(t.fn, 1);
  EXPECT_EQ(t.missing, 1);
  EXPECT_DOUBLE_EQ(t.tpr(), 0.0);
  EXPECT_TRUE(std::isnan(t.fpr()));  // no free image
  EXPECT_THROW(ev::CollisionDetectionAccumulator(std::nan("")), std::invalid_argument);
}

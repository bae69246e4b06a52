#include "visual_collision_learning/collision/observed_body_motion.h"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

namespace collision = visual_collision_learning::collision;
namespace vision = visual_collision_learning::vision;

namespace {

vision::FeatureSet frame(const std::vector<Eigen::Vector2d>& points) {
  vision::FeatureSet f;
  f.descriptors = cv::Mat::zeros(static_cast<int>(points.size()), vision::kDescriptorSize, CV_32F);
  for (const Eigen::Vector2d& p : points) {
    vision::Keypoint k;
    k.x = static_cast<float>(p.x());
    k.y = static_cast<float>(p.y());
    k.size = 4.0f;
    f.keypoints.push_back(k);
  }
  return f;
}

/// Before keypoint k at before[k] matched to after keypoint k at before[k] + motion[k].
struct Pair {
  vision::FeatureSet before, after;
  vision::MatchResult matches;
};

Pair pairs(const std::vector<Eigen::Vector2d>& before, const std::vector<Eigen::Vector2d>& motion) {
  Pair p;
  std::vector<Eigen::Vector2d> after;
  for (std::size_t k = 0; k < before.size(); ++k) {
    after.push_back(before[k] + motion[k]);
    p.matches.matches.push_back(vision::Match{static_cast<int>(k), static_cast<int>(k), 0.0f});
  }
  p.before = frame(before);
  p.after = frame(after);
  return p;
}

/// Five matches within 20 px of (100, 100), one of them a wrong match (30, 40); one far away moving (50, 50).
Pair armAndOutliers() {
  return pairs({{100, 100}, {110, 100}, {100, 90}, {95, 105}, {100, 119.5}, {300, 300}},
               {{1.0, 0.0}, {1.2, 0.2}, {0.8, -0.2}, {30.0, 40.0}, {1.0, 0.1}, {50.0, 50.0}});
}

}  // namespace

TEST(ObservedBodyMotion, ComponentWiseMedianIgnoresTheOutlierAndFarMatches) {
  const Pair p = armAndOutliers();
  // x: {1, 1.2, 0.8, 30, 1} -> 1; y: {0, 0.2, -0.2, 40, 0.1} -> 0.1 (float positions: within 1e-5 px).
  const collision::BodyMotion m = collision::observedBodyMotion(p.before, p.after, p.matches, {100, 100}, 20.0, 3);
  ASSERT_TRUE(m.valid) << m.reason;
  EXPECT_EQ(m.count, 5);
  EXPECT_NEAR(m.displacement_px.x(), 1.0, 1e-5);
  EXPECT_NEAR(m.displacement_px.y(), 0.1, 1e-5);
  EXPECT_TRUE(m.reason.empty());
}

TEST(ObservedBodyMotion, EvenCountTakesTheMeanOfTheMiddleTwo) {
  // (100, 119.5) is 19.5 px away: with radius 19 only four remain. x: {0.8, 1, 1.2, 30} -> 1.1;
  // y: {-0.2, 0, 0.2, 40} -> 0.1.
  const Pair p = armAndOutliers();
  const collision::BodyMotion m = collision::observedBodyMotion(p.before, p.after, p.matches, {100, 100}, 19.0, 3);
  ASSERT_TRUE(m.valid);
  EXPECT_EQ(m.count, 4);
  EXPECT_NEAR(m.displacement_px.x(), 1.1, 1e-5);
  EXPECT_NEAR(m.displacement_px.y(), 0.1, 1e-5);
}

TEST(ObservedBodyMotion, TheRadiusIsInclusive) {
  const Pair p = pairs({{120, 100}, {100, 100}}, {{2, 0}, {4, 0}});
  const collision::BodyMotion m = collision::observedBodyMotion(p.before, p.after, p.matches, {100, 100}, 20.0, 2);
  ASSERT_TRUE(m.valid);
  EXPECT_EQ(m.count, 2);
  EXPECT_NEAR(m.displacement_px.x(), 3.0, 1e-5);
}

TEST(ObservedBodyMotion, TooFewMatchesIsInvalidNotZero) {
  const Pair p = armAndOutliers();
  const collision::BodyMotion m = collision::observedBodyMotion(p.before, p.after, p.matches, {100, 100}, 20.0, 6);
  EXPECT_FALSE(m.valid);
  EXPECT_EQ(m.count, 5);
  EXPECT_NE(m.reason.find("5 matches within 20 px of x(t), fewer than 6"), std::string::npos) << m.reason;
  // Nowhere near any match.
  const collision::BodyMotion none = collision::observedBodyMotion(p.before, p.after, p.matches, {500, 0}, 20.0, 1);
  EXPECT_FALSE(none.valid);
  EXPECT_EQ(none.count, 0);
}

TEST(ObservedBodyMotion, RejectsBadArguments) {
  Pair p = armAndOutliers();
  EXPECT_THROW(collision::observedBodyMotion(p.before, p.after, p.matches, {100, 100}, 0.0, 3), std::invalid_argument);
  EXPECT_THROW(collision::observedBodyMotion(p.before, p.after, p.matches, {100, 100}, 20.0, 0), std::invalid_argument);
  EXPECT_THROW(collision::observedBodyMotion(p.before, p.after, p.matches,
                                             {std::numeric_limits<double>::quiet_NaN(), 100}, 20.0, 3),
               std::invalid_argument);
  p.matches.matches.push_back(vision::Match{0, 99, 0.0f});
  EXPECT_THROW(collision::observedBodyMotion(p.before, p.after, p.matches, {100, 100}, 20.0, 3), std::invalid_argument);
}

TEST(BodyMotionAsPredicted, KeepsOnlyTheMatchesThatMovedAsPredicted) {
  // Around (100, 100): three arm matches moved ~(10, 0), four background ones did not. All seven medians: x 0.
  const Pair p = pairs({{100, 100}, {105, 100}, {95, 102}, {100, 110}, {110, 95}, {90, 95}, {100, 88}},
                       {{10, 0}, {9.5, 0.5}, {11, -1}, {0, 0}, {0, 0}, {0, 0}, {0, 0}});
  const collision::BodyMotion all = collision::observedBodyMotion(p.before, p.after, p.matches, {100, 100}, 25.0, 3);
  ASSERT_TRUE(all.valid);
  EXPECT_NEAR(all.displacement_px.x(), 0.0, 1e-5);
  // Tolerance 3 px around (10, 0): |(-0.5, 0.5)|, |(1, -1)| pass; the static ones are 10 px off.
  const collision::BodyMotion moved =
      collision::bodyMotionAsPredicted(p.before, p.after, p.matches, {100, 100}, 25.0, {10, 0}, 3.0, 3);
  ASSERT_TRUE(moved.valid) << moved.reason;
  EXPECT_EQ(moved.count, 3);
  EXPECT_NEAR(moved.displacement_px.x(), 10.0, 1e-5);
  EXPECT_NEAR(moved.displacement_px.y(), 0.0, 1e-5);
  // Tolerance boundary: |(11, -1) - (10, 0)| = sqrt(2) = 1.41421...; with 1.414 only two pass.
  const collision::BodyMotion tight =
      collision::bodyMotionAsPredicted(p.before, p.after, p.matches, {100, 100}, 25.0, {10, 0}, 1.414, 3);
  EXPECT_FALSE(tight.valid);
  EXPECT_EQ(tight.count, 2);
  EXPECT_THROW(collision::bodyMotionAsPredicted(p.before, p.after, p.matches, {100, 100}, 25.0, {10, 0}, -1.0, 3),
               std::invalid_argument);
}

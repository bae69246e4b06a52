#include "visual_collision_learning/collision/consistent_recognizer.h"

#include "../support/config_test_support.h"

#include <gtest/gtest.h>

#include <limits>
#include <memory>
#include <vector>

#include "visual_collision_learning/collision/paper_recognizer.h"

namespace collision = visual_collision_learning::collision;
namespace vision = visual_collision_learning::vision;

namespace {

/// Learnt at a contact with the body at (100, 100): entry k has descriptor 200 e_k at (100 + 10 k, 100), size 4 px,
/// k = 0..3.
std::shared_ptr<collision::CollisionFeatureMemory> fourEntries() {
  auto memory = std::make_shared<collision::CollisionFeatureMemory>();
  for (int k = 0; k < 4; ++k) {
    collision::CollisionFeature f;
    f.descriptor[static_cast<std::size_t>(k)] = 200.0f;
    f.keypoint.x = 100.0f + 10.0f * k;
    f.keypoint.y = 100.0f;
    f.keypoint.size = 4.0f;
    f.body_px = Eigen::Vector2d(100, 100);
    EXPECT_TRUE(memory->add(f));
  }
  return memory;
}

struct Point {
  float x, y;
  int dimension;  ///< descriptor 200 e_dimension
  float size = 4.0f;
};

vision::FeatureSet frame(const std::vector<Point>& points) {
  vision::FeatureSet f;
  f.descriptors = cv::Mat::zeros(static_cast<int>(points.size()), vision::kDescriptorSize, CV_32F);
  for (std::size_t i = 0; i < points.size(); ++i) {
    vision::Keypoint k;
    k.x = points[i].x;
    k.y = points[i].y;
    k.size = points[i].size;
    f.keypoints.push_back(k);
    f.descriptors.at<float>(static_cast<int>(i), points[i].dimension) = 200.0f;
  }
  return f;
}

/// Entries 0, 1, 2 seen with their offsets from the learnt place kept, shifted by (dx, dy).
vision::FeatureSet obstacleAt(float dx, float dy) {
  return frame({{100 + dx, 100 + dy, 0}, {110 + dx, 100 + dy, 1}, {120 + dx, 100 + dy, 2}, {dx, 400, 60}});
}

collision::RecognitionContext bodyAt(double x, double y) {
  collision::RecognitionContext c;
  c.body_known = true;
  c.body_px = Eigen::Vector2d(x, y);
  return c;
}

}  // namespace

TEST(ConsistentRecognizer, RecognisesATrueCollisionFrame) {
  collision::ConsistentRecognizer recognizer(fourEntries());
  EXPECT_EQ(recognizer.name(), "consistent");
  const collision::Recognition r = recognizer.recognize(obstacleAt(0, 0), bodyAt(105, 102));
  EXPECT_EQ(r.recognizer, "consistent");
  EXPECT_TRUE(r.collision) << r.reason;
  EXPECT_EQ(r.feature_indices, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(r.memory_indices, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(r.positions_px[2], Eigen::Vector2d(120, 100));
  EXPECT_EQ(r.score, 3.0);
  EXPECT_NE(r.reason.find("3 keypoints within 80 px of the body, 3 match the memory of 4, 3 at an agreeing scale, "
                          "3 distinct entries (need 3)"),
            std::string::npos)
      << r.reason;
}

TEST(ConsistentRecognizer, RejectsMemorisedFeaturesFarFromTheBodyWhereThePaperAlarms) {
  // The obstacle's memorised texture in view while the arm is at (400, 300), 300 px away: no contact.
  auto memory = fourEntries();
  collision::PaperRecognizer paper(memory);
  collision::ConsistentRecognizer consistent(memory);
  const vision::FeatureSet f = obstacleAt(0, 0);
  const collision::Recognition p = paper.recognize(f, bodyAt(400, 300));
  const collision::Recognition c = consistent.recognize(f, bodyAt(400, 300));
  EXPECT_TRUE(p.collision) << p.reason;  // the paper's false alarm
  EXPECT_FALSE(c.collision) << c.reason;
  EXPECT_TRUE(c.feature_indices.empty());
  EXPECT_NE(c.reason.find("0 keypoints within 80 px of the body"), std::string::npos) << c.reason;
}

TEST(ConsistentRecognizer, DoesNotNeedTheObstacleWhereItWasLearnt) {
  // The obstacle moved by (200, 150) px and the arm touches it there: recognised, the memorised image position is
  // not a gate.
  collision::ConsistentRecognizer recognizer(fourEntries());
  const collision::Recognition r = recognizer.recognize(obstacleAt(200, 150), bodyAt(310, 255));
  EXPECT_TRUE(r.collision) << r.reason;
  EXPECT_EQ(r.positions_px[0], Eigen::Vector2d(300, 250));
}

TEST(ConsistentRecognizer, TheScaleMustAgree) {
  collision::ConsistentRecognizer recognizer(fourEntries());  // max_size_ratio 1.6, entries of size 4
  // Sizes 6 (ratio 1.5: agrees), 2.5 (4 / 2.5 = 1.6, the bound: agrees), 12 (3: does not).
  const vision::FeatureSet f = frame({{100, 100, 0, 6.0f}, {110, 100, 1, 2.5f}, {120, 100, 2, 12.0f}});
  const collision::Recognition r = recognizer.recognize(f, bodyAt(110, 100));
  EXPECT_FALSE(r.collision);
  EXPECT_EQ(r.feature_indices, (std::vector<int>{0, 1}));
  // The paper recogniser counts all three.
  collision::PaperRecognizer paper(fourEntries());
  EXPECT_TRUE(paper.recognize(f, bodyAt(110, 100)).collision);
}

TEST(ConsistentRecognizer, OneMemoryEntryCountsOnce) {
  // Three keypoints that all look like entry 0 (a repeated texture): the paper counts three, we count one.
  const vision::FeatureSet f = frame({{100, 100, 0}, {104, 100, 0}, {108, 100, 0}});
  auto memory = fourEntries();
  EXPECT_TRUE(collision::PaperRecognizer(memory).recognize(f, bodyAt(100, 100)).collision);
  collision::ConsistentRecognizer recognizer(memory);
  const collision::Recognition r = recognizer.recognize(f, bodyAt(100, 100));
  EXPECT_FALSE(r.collision);
  EXPECT_EQ(r.feature_indices, (std::vector<int>{0}));  // equal distances: the lowest keypoint index keeps it
  EXPECT_EQ(r.score, 1.0);
}

TEST(ConsistentRecognizer, TheNearBodyGateIsInclusive) {
  collision::ConsistentRecognizerConfig c;
  c.near_body_px = 20.0;
  collision::ConsistentRecognizer recognizer(fourEntries(), c);
  // Keypoints at 0, 10 and 20 px from the body at (100, 100): all in; at 20.01 px: out.
  EXPECT_TRUE(recognizer.recognize(obstacleAt(0, 0), bodyAt(100, 100)).collision);
  EXPECT_FALSE(recognizer.recognize(obstacleAt(0, 0), bodyAt(99.99, 100)).collision);
}

TEST(ConsistentRecognizer, AnUnknownBodyOrEmptyMemoryRecognisesNothingAndSaysSo) {
  collision::ConsistentRecognizer recognizer(fourEntries());
  const collision::Recognition unknown = recognizer.recognize(obstacleAt(0, 0), collision::RecognitionContext());
  EXPECT_FALSE(unknown.collision);
  EXPECT_NE(unknown.reason.find("body position is unknown"), std::string::npos) << unknown.reason;
  collision::ConsistentRecognizer empty(std::make_shared<collision::CollisionFeatureMemory>());
  const collision::Recognition none = empty.recognize(obstacleAt(0, 0), bodyAt(100, 100));
  EXPECT_FALSE(none.collision);
  EXPECT_NE(none.reason.find("memory is empty"), std::string::npos) << none.reason;
  EXPECT_THROW(recognizer.recognize(obstacleAt(0, 0), bodyAt(std::numeric_limits<double>::quiet_NaN(), 0)),
               std::invalid_argument);
}

TEST(ConsistentRecognizerConfig, ValidationNamesTheField) {
  auto field = [](const collision::ConsistentRecognizerConfig& c) {
    return visual_collision_learning::testing::rejectedField(c);
  };
  collision::ConsistentRecognizerConfig c;
  EXPECT_EQ(field(c), "(accepted)");
  c.near_body_px = 0.0;
  EXPECT_EQ(field(c), "collision.consistent.near_body_px");
  c = collision::ConsistentRecognizerConfig();
  c.max_size_ratio = 0.9;
  EXPECT_EQ(field(c), "collision.consistent.max_size_ratio");
  c = collision::ConsistentRecognizerConfig();
  c.ratio = 0.0;
  EXPECT_EQ(field(c), "collision.consistent.ratio");
  c = collision::ConsistentRecognizerConfig();
  c.match_distance = -5.0;
  EXPECT_EQ(field(c), "collision.consistent.match_distance");
  c = collision::ConsistentRecognizerConfig();
  c.min_matches = 0;
  EXPECT_EQ(field(c), "collision.consistent.min_matches");
  EXPECT_THROW(collision::ConsistentRecognizer(nullptr), std::invalid_argument);
}

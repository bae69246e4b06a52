#include "visual_collision_learning/collision/paper_recognizer.h"

#include "../support/config_test_support.h"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

namespace collision = visual_collision_learning::collision;
namespace vision = visual_collision_learning::vision;

namespace {

/// Entry k: descriptor 200 e_k at (100 + 10 k, 100), size 4 px, for k = 0..3.
std::shared_ptr<collision::CollisionFeatureMemory> fourEntries() {
  auto memory = std::make_shared<collision::CollisionFeatureMemory>();
  for (int k = 0; k < 4; ++k) {
    collision::CollisionFeature f;
    f.descriptor[static_cast<std::size_t>(k)] = 200.0f;
    f.keypoint.x = 100.0f + 10.0f * k;
    f.keypoint.y = 100.0f;
    f.keypoint.size = 4.0f;
    EXPECT_TRUE(memory->add(f));
  }
  return memory;
}

struct Point {
  float x, y;
  int dimension;  ///< descriptor 200 e_dimension (+ offset on dimension 127)
  float offset = 0.0f;
};

vision::FeatureSet frame(const std::vector<Point>& points) {
  vision::FeatureSet f;
  f.descriptors = cv::Mat::zeros(static_cast<int>(points.size()), vision::kDescriptorSize, CV_32F);
  for (std::size_t i = 0; i < points.size(); ++i) {
    vision::Keypoint k;
    k.x = points[i].x;
    k.y = points[i].y;
    k.size = 4.0f;
    f.keypoints.push_back(k);
    f.descriptors.at<float>(static_cast<int>(i), points[i].dimension) = 200.0f;
    f.descriptors.at<float>(static_cast<int>(i), 127) = points[i].offset;
  }
  return f;
}

}  // namespace

TEST(PaperRecognizer, RecognisesAFrameWithEnoughMemorisedFeatures) {
  collision::PaperRecognizer recognizer(fourEntries());
  EXPECT_EQ(recognizer.name(), "paper");
  // Keypoints 1, 2, 4 carry entries 0, 2, 3 (a little off: 10 from each); 0 and 3 carry unknown descriptors.
  const vision::FeatureSet f =
      frame({{10, 10, 50}, {101, 99, 0, 10}, {120, 100, 2, 10}, {300, 40, 60}, {130, 101, 3, 10}});
  const collision::Recognition r = recognizer.recognize(f, collision::RecognitionContext());
  EXPECT_EQ(r.recognizer, "paper");
  EXPECT_TRUE(r.collision) << r.reason;
  EXPECT_EQ(r.feature_indices, (std::vector<int>{1, 2, 4}));
  EXPECT_EQ(r.memory_indices, (std::vector<int>{0, 2, 3}));
  ASSERT_EQ(r.positions_px.size(), 3u);
  EXPECT_EQ(r.positions_px[0], Eigen::Vector2d(101, 99));
  EXPECT_EQ(r.score, 3.0);
  EXPECT_NE(r.reason.find("3 of 5 keypoints match the memory of 4 (need 3)"), std::string::npos) << r.reason;
}

TEST(PaperRecognizer, TooFewMatchesOrTooFarIsNoCollision) {
  collision::PaperRecognizer recognizer(fourEntries());
  const collision::Recognition two =
      recognizer.recognize(frame({{1, 1, 0}, {2, 2, 1}}), collision::RecognitionContext());
  EXPECT_FALSE(two.collision);
  EXPECT_EQ(two.score, 2.0);
  // Exactly match_distance = 200 away from entry 0 (offset 200 on dimension 127): not < 200, no match.
  const collision::Recognition far =
      recognizer.recognize(frame({{1, 1, 0, 200}, {2, 2, 1}, {3, 3, 2}}), collision::RecognitionContext());
  EXPECT_FALSE(far.collision);
  EXPECT_EQ(far.feature_indices, (std::vector<int>{1, 2}));
}

TEST(PaperRecognizer, AnEmptyMemoryRecognisesNothingAndSaysSo) {
  collision::PaperRecognizer recognizer(std::make_shared<collision::CollisionFeatureMemory>());
  const collision::Recognition r = recognizer.recognize(frame({{1, 1, 0}, {2, 2, 1}, {3, 3, 2}}), {});
  EXPECT_FALSE(r.collision);
  EXPECT_TRUE(r.feature_indices.empty());
  EXPECT_NE(r.reason.find("memory is empty"), std::string::npos) << r.reason;
}

TEST(PaperRecognizer, FollowsTheMemoryAsItGrows) {
  auto memory = std::make_shared<collision::CollisionFeatureMemory>();
  collision::PaperRecognizerConfig c;
  c.min_matches = 1;
  collision::PaperRecognizer recognizer(memory, c);
  const vision::FeatureSet f = frame({{1, 1, 9}});
  EXPECT_FALSE(recognizer.recognize(f, {}).collision);
  collision::CollisionFeature e;
  e.descriptor[9] = 200.0f;
  memory->add(e);
  EXPECT_TRUE(recognizer.recognize(f, {}).collision);
  memory->clear();
  EXPECT_FALSE(recognizer.recognize(f, {}).collision);
}

TEST(PaperRecognizer, RejectsAMalformedFrameNullMemoryAndBadConfig) {
  collision::PaperRecognizer recognizer(fourEntries());
  vision::FeatureSet bad = frame({{1, 1, 0}});
  bad.descriptors = cv::Mat::zeros(1, 64, CV_32F);
  EXPECT_THROW(recognizer.recognize(bad, {}), std::invalid_argument);
  EXPECT_THROW(collision::PaperRecognizer(nullptr), std::invalid_argument);
  auto field = [](const collision::PaperRecognizerConfig& c) {
    return visual_collision_learning::testing::rejectedField(c);
  };
  collision::PaperRecognizerConfig c;
  EXPECT_EQ(field(c), "(accepted)");
  c.match_distance = 0.0;
  EXPECT_EQ(field(c), "collision.paper.match_distance");
  c = collision::PaperRecognizerConfig();
  c.ratio = 1.01;
  EXPECT_EQ(field(c), "collision.paper.ratio");
  c = collision::PaperRecognizerConfig();
  c.min_matches = 0;
  EXPECT_EQ(field(c), "collision.paper.min_matches");
  EXPECT_THROW(collision::PaperRecognizer(fourEntries(), c), collision::ConfigError);
}

#include "visual_collision_learning/collision/emerged_features.h"
#include "visual_collision_learning/collision/scene_memory.h"

#include <gtest/gtest.h>

#include <vector>

namespace collision = visual_collision_learning::collision;
namespace vision = visual_collision_learning::vision;

namespace {

/// One keypoint per (x, y, k): descriptor 200 e_k (distinct ones are 282.8 apart).
vision::FeatureSet frame(const std::vector<std::tuple<float, float, int>>& points) {
  vision::FeatureSet f;
  f.descriptors = cv::Mat::zeros(static_cast<int>(points.size()), vision::kDescriptorSize, CV_32F);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto [x, y, k] = points[i];
    vision::Keypoint kp;
    kp.x = x;
    kp.y = y;
    kp.size = 4;
    f.keypoints.push_back(kp);
    f.descriptors.at<float>(static_cast<int>(i), k) = 200;
  }
  return f;
}

TEST(SceneMemory, AFeatureIsSeenBeforeOnlyAtItsPlaceWithItsDescriptor) {
  collision::SceneMemory memory;  // 3 px, 150 descriptor units
  EXPECT_FALSE(memory.config().enabled);  // the learner keeps one only when asked: the paper has none
  memory.add(frame({{100, 100, 0}, {200, 50, 1}}));
  EXPECT_EQ(memory.size(), 2u);
  EXPECT_EQ(memory.frames(), 1u);
  const vision::FeatureSet now = frame({{102, 101.5, 0},   // 2.5 px away, same descriptor: seen
                                        {104, 100, 0},     // 4 px away: not
                                        {100, 100, 2},     // same place, another descriptor (282.8 away): not
                                        {201, 50, 1},      // seen
                                        {-300, -300, 1}}); // far outside the image: not, and no crash
  EXPECT_TRUE(memory.seen(now, 0));
  EXPECT_FALSE(memory.seen(now, 1));
  EXPECT_FALSE(memory.seen(now, 2));
  EXPECT_TRUE(memory.seen(now, 3));
  EXPECT_FALSE(memory.seen(now, 4));
  EXPECT_THROW(memory.seen(now, 5), std::invalid_argument);
}

TEST(SceneMemory, APlaceKeepsItsNewestFeatures) {
  collision::SceneMemoryConfig c;
  c.per_place = 2;
  collision::SceneMemory memory(c);
  for (int k = 0; k < 3; ++k) memory.add(frame({{100.5f, 100.5f, k}}));  // one cell, three descriptors
  EXPECT_EQ(memory.size(), 2u);
  const vision::FeatureSet now = frame({{100.5f, 100.5f, 0}, {100.5f, 100.5f, 1}, {100.5f, 100.5f, 2}});
  EXPECT_FALSE(memory.seen(now, 0));  // the oldest was replaced
  EXPECT_TRUE(memory.seen(now, 1));
  EXPECT_TRUE(memory.seen(now, 2));
}

TEST(SceneMemory, ConfigOutOfRangeNamesTheField) {
  collision::SceneMemoryConfig c;
  c.seen_px = 0;
  try {
    collision::SceneMemory m(c);
    FAIL() << "no exception";
  } catch (const collision::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "collision.scene_memory.seen_px");
  }
  c = collision::SceneMemoryConfig();
  c.per_place = 0;
  EXPECT_THROW(collision::SceneMemory{c}, collision::ConfigError);
  vision::FeatureSet bad = frame({{1, 1, 0}});
  bad.keypoints.push_back(bad.keypoints[0]);  // two keypoints, one descriptor row
  collision::SceneMemory m;
  EXPECT_THROW(m.add(bad), std::invalid_argument);
  EXPECT_EQ(m.size(), 0u);
}

TEST(SceneMemory, TheFilterDropsWhatWasSeenBeforeAndKeepsWhatIsNew) {
  collision::SceneMemory memory;
  memory.add(frame({{100, 100, 0}}));  // the box's corner, seen while the arm moved freely
  const vision::FeatureSet after = frame({{100, 100, 0}, {110, 100, 1}});  // the corner, and a new keypoint at the contact
  const vision::NoiseFeatureStore no_noise;
  collision::EmergedFilterConfig config;
  const collision::EmergedFilterResult r =
      collision::filterEmerged(after, {0, 1}, no_noise, Eigen::Vector2d(105, 100), config, nullptr, &memory);
  EXPECT_EQ(r.kept, std::vector<int>{1});
  ASSERT_EQ(r.dropped.size(), 1u);
  EXPECT_EQ(r.dropped[0].index, 0);
  EXPECT_EQ(r.dropped[0].reason, collision::DropReason::kSeenBefore);
  EXPECT_EQ(collision::toString(collision::DropReason::kSeenBefore), "seen_before");
  // Without a scene memory both are kept, as before.
  EXPECT_EQ(collision::filterEmerged(after, {0, 1}, no_noise, Eigen::Vector2d(105, 100), config).kept.size(), 2u);
}

}  // namespace

#include "visual_collision_learning/collision/emerged_features.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace collision = visual_collision_learning::collision;
namespace vision = visual_collision_learning::vision;

namespace {

struct Spec {
  float x, y, size;
  std::vector<std::pair<int, float>> descriptor;  ///< (dimension, value) pairs, the rest 0
};

vision::FeatureSet frame(const std::vector<Spec>& specs) {
  vision::FeatureSet f;
  f.descriptors = cv::Mat::zeros(static_cast<int>(specs.size()), vision::kDescriptorSize, CV_32F);
  for (std::size_t i = 0; i < specs.size(); ++i) {
    vision::Keypoint k;
    k.x = specs[i].x;
    k.y = specs[i].y;
    k.size = specs[i].size;
    f.keypoints.push_back(k);
    for (const auto& [d, v] : specs[i].descriptor) f.descriptors.at<float>(static_cast<int>(i), d) = v;
  }
  return f;
}

/// After frame, body at (100, 100). Descriptors 200 e_k: distinct ones are 282.8 apart.
///   0 (100, 100) e0  matched            3 (105, 100) e3  emerged, a noise feature (distance 0)
///   1 (110, 100) e1  emerged, kept      4 (300, 100) e4  emerged, 200 px from the body
///   2 (90, 100)  e2  matched            5 (100, 120) e5  emerged, size 1 px
///   6 (100, 80)  200 e6 + 150 e7: emerged, exactly 150 from the noise feature 200 e6
vision::FeatureSet afterFrame() {
  return frame({{100, 100, 4, {{0, 200}}},
                {110, 100, 4, {{1, 200}}},
                {90, 100, 4, {{2, 200}}},
                {105, 100, 4, {{3, 200}}},
                {300, 100, 4, {{4, 200}}},
                {100, 120, 1, {{5, 200}}},
                {100, 80, 4, {{6, 200}, {7, 150}}}});
}

/// Noise features: 200 e3 (exactly keypoint 3) and 200 e6 (150 from keypoint 6).
vision::NoiseFeatureStore noiseStore() {
  vision::NoiseFeatureStore store;
  store.add(frame({{0, 0, 4, {{3, 200}}}, {0, 0, 4, {{6, 200}}}}), {0, 1});
  return store;
}

vision::MatchResult matchResult() {
  vision::MatchResult m;
  m.matches = {{0, 0, 0.0f}, {1, 2, 0.0f}};
  m.unmatched_after = {1, 3, 4, 5, 6};
  return m;
}

std::vector<collision::DropReason> reasons(const collision::EmergedFilterResult& r) {
  std::vector<collision::DropReason> out;
  for (const auto& d : r.dropped) out.push_back(d.reason);
  return out;
}

std::vector<int> droppedIndices(const collision::EmergedFilterResult& r) {
  std::vector<int> out;
  for (const auto& d : r.dropped) out.push_back(d.index);
  return out;
}

}  // namespace

TEST(EmergedFeatures, AreTheUnmatchedAfterKeypoints) {
  EXPECT_EQ(collision::emergedFeatures(afterFrame(), matchResult()), (std::vector<int>{1, 3, 4, 5, 6}));
  vision::MatchResult bad = matchResult();
  bad.unmatched_after.push_back(7);
  EXPECT_THROW(collision::emergedFeatures(afterFrame(), bad), std::invalid_argument);
  EXPECT_TRUE(collision::emergedFeatures(vision::FeatureSet(), vision::MatchResult()).empty());
}

TEST(FilterEmerged, NoiseSpatialGateAndSize) {
  collision::EmergedFilterConfig c;
  c.noise_distance = 150.0;
  c.spatial_gate = true;
  c.near_body_px = 80.0;
  c.min_size_px = 2.0;
  const collision::EmergedFilterResult r =
      collision::filterEmerged(afterFrame(), {1, 3, 4, 5, 6}, noiseStore(), Eigen::Vector2d(100, 100), c);
  // 6 is at distance 150 from noise 200 e6: not < 150, kept.
  EXPECT_EQ(r.kept, (std::vector<int>{1, 6}));
  EXPECT_EQ(droppedIndices(r), (std::vector<int>{3, 4, 5}));
  EXPECT_EQ(reasons(r),
            (std::vector<collision::DropReason>{collision::DropReason::kNoise, collision::DropReason::kFarFromBody,
                                                collision::DropReason::kTooSmall}));
  EXPECT_EQ(r.dropped[0].value, 0.0);    // descriptor distance to the noise feature
  EXPECT_EQ(r.dropped[1].value, 200.0);  // px from the body
  EXPECT_EQ(r.dropped[2].value, 1.0);    // size px
  EXPECT_EQ(collision::toString(r.dropped[0].reason), "noise");
  EXPECT_EQ(collision::toString(r.dropped[1].reason), "far_from_body");
  EXPECT_EQ(collision::toString(r.dropped[2].reason), "too_small");

  // A slightly larger noise distance catches 6 too.
  c.noise_distance = 150.001;
  EXPECT_EQ(collision::filterEmerged(afterFrame(), {1, 3, 4, 5, 6}, noiseStore(), Eigen::Vector2d(100, 100), c).kept,
            (std::vector<int>{1}));
}

TEST(FilterEmerged, ThePaperFilterAloneDropsOnlyNoise) {
  collision::EmergedFilterConfig c;
  c.spatial_gate = false;
  c.min_size_px = 0.0;
  const collision::EmergedFilterResult r =
      collision::filterEmerged(afterFrame(), {1, 3, 4, 5, 6}, noiseStore(), std::nullopt, c);
  EXPECT_EQ(r.kept, (std::vector<int>{1, 4, 5, 6}));
  EXPECT_EQ(droppedIndices(r), (std::vector<int>{3}));
  // An empty noise store drops nothing.
  EXPECT_EQ(collision::filterEmerged(afterFrame(), {1, 3, 4, 5, 6}, vision::NoiseFeatureStore(), std::nullopt, c).kept,
            (std::vector<int>{1, 3, 4, 5, 6}));
}

TEST(FilterEmerged, TheSpatialGateNeedsTheBody) {
  const collision::EmergedFilterResult r =
      collision::filterEmerged(afterFrame(), {1, 4}, noiseStore(), std::nullopt, collision::EmergedFilterConfig());
  EXPECT_TRUE(r.kept.empty());
  EXPECT_EQ(reasons(r), (std::vector<collision::DropReason>{collision::DropReason::kBodyUnknown,
                                                            collision::DropReason::kBodyUnknown}));
  EXPECT_TRUE(std::isnan(r.dropped[0].value));
  // The gate boundary is inclusive: keypoint 1 is 10 px from the body.
  collision::EmergedFilterConfig c;
  c.near_body_px = 10.0;
  EXPECT_EQ(collision::filterEmerged(afterFrame(), {1}, noiseStore(), Eigen::Vector2d(100, 100), c).kept,
            (std::vector<int>{1}));
  c.near_body_px = 9.999;
  EXPECT_TRUE(collision::filterEmerged(afterFrame(), {1}, noiseStore(), Eigen::Vector2d(100, 100), c).kept.empty());
}

TEST(FilterEmerged, RejectsBadIndicesAndConfig) {
  EXPECT_THROW(collision::filterEmerged(afterFrame(), {7}, noiseStore(), Eigen::Vector2d(100, 100)),
               std::invalid_argument);
  EXPECT_THROW(collision::filterEmerged(afterFrame(), {-1}, noiseStore(), Eigen::Vector2d(100, 100)),
               std::invalid_argument);
  collision::EmergedFilterConfig c;
  c.noise_distance = 0.0;
  try {
    collision::filterEmerged(afterFrame(), {1}, noiseStore(), Eigen::Vector2d(100, 100), c);
    ADD_FAILURE() << "accepted noise_distance = 0";
  } catch (const collision::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "collision.filter.noise_distance");
  }
  c = collision::EmergedFilterConfig();
  c.near_body_px = -1.0;
  EXPECT_THROW(c.validate(), collision::ConfigError);
  c = collision::EmergedFilterConfig();
  c.min_size_px = -1.0;
  try {
    c.validate();
    ADD_FAILURE();
  } catch (const collision::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "collision.filter.min_size_px");
  }
}

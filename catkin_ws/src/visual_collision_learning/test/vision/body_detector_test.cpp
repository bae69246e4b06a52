#include "visual_collision_learning/vision/body_detector.h"

#include "visual_collision_learning/vision/config_error.h"
#include "visual_collision_learning/vision/sift_extractor.h"
#include "../support/synthetic_texture.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace vision = visual_collision_learning::vision;

namespace {

std::vector<float> randomDescriptor(cv::RNG& rng) {
  std::vector<float> d(vision::kDescriptorSize);
  for (float& v : d) v = rng.uniform(0.0f, 100.0f);
  return d;
}

void append(vision::FeatureSet& set, float x, float y, const std::vector<float>& d) {
  vision::Keypoint k;
  k.x = x;
  k.y = y;
  k.size = 6.0f;
  set.keypoints.push_back(k);
  set.descriptors.push_back(cv::Mat(1, vision::kDescriptorSize, CV_32F, const_cast<float*>(d.data())));
}

/// A synthetic frame pair: 40 "body" features in a 60 x 40 px box moving by (6, -2) px, 300 static
/// features over the frame, 5 features that vanish and 10 that appear. The after frame is stored in
/// reverse order, so after indices differ from before indices.
struct SyntheticPair {
  vision::FeatureSet before, after;
  std::vector<int> body_after;      ///< after indices of the body features, ascending
  std::vector<int> appeared_after;  ///< after indices of the new features, ascending
  cv::Point2d body_centroid_after;  ///< mean position of the body features in the after frame
};

SyntheticPair syntheticPair(std::uint64_t seed, cv::Point2f motion = cv::Point2f(6.0f, -2.0f)) {
  cv::RNG rng(seed);
  struct F {
    float x, y;
    std::vector<float> d;
    bool body;
  };
  std::vector<F> before, after;
  for (int k = 0; k < 40; ++k) {
    F f{rng.uniform(300.0f, 360.0f), rng.uniform(200.0f, 240.0f), randomDescriptor(rng), true};
    before.push_back(f);
    F g = f;
    g.x += motion.x;
    g.y += motion.y;
    for (float& v : g.d) v += rng.uniform(-2.0f, 2.0f);
    after.push_back(g);
  }
  for (int k = 0; k < 300; ++k) {
    F f{rng.uniform(0.0f, 640.0f), rng.uniform(0.0f, 480.0f), randomDescriptor(rng), false};
    if (f.x > 280 && f.x < 380 && f.y > 180 && f.y < 260) continue;  // keep the body area free
    before.push_back(f);
    F g = f;
    g.x += rng.uniform(-0.3f, 0.3f);  // localisation jitter
    g.y += rng.uniform(-0.3f, 0.3f);
    for (float& v : g.d) v += rng.uniform(-2.0f, 2.0f);
    after.push_back(g);
  }
  for (int k = 0; k < 5; ++k) {
    before.push_back(F{rng.uniform(0.0f, 640.0f), rng.uniform(0.0f, 480.0f), randomDescriptor(rng), false});
  }
  const std::size_t matched_after = after.size();
  for (int k = 0; k < 10; ++k) {
    after.push_back(F{rng.uniform(0.0f, 640.0f), rng.uniform(0.0f, 480.0f), randomDescriptor(rng), false});
  }
  SyntheticPair pair;
  for (const F& f : before) append(pair.before, f.x, f.y, f.d);
  const int n = static_cast<int>(after.size());
  cv::Point2d sum(0, 0);
  int bodies = 0;
  for (int k = n - 1; k >= 0; --k) {
    const int index = n - 1 - k;
    append(pair.after, after[k].x, after[k].y, after[k].d);
    if (after[k].body) {
      pair.body_after.push_back(index);
      sum += cv::Point2d(after[k].x, after[k].y);
      ++bodies;
    }
    if (static_cast<std::size_t>(k) >= matched_after) pair.appeared_after.push_back(index);
  }
  std::sort(pair.body_after.begin(), pair.body_after.end());
  std::sort(pair.appeared_after.begin(), pair.appeared_after.end());
  pair.body_centroid_after = sum / bodies;
  return pair;
}

using visual_collision_learning::test_support::syntheticTexture;

}  // namespace

TEST(BodyDetector, ConfigOutOfRangeNamesTheParameter) {
  const std::vector<std::pair<std::function<void(vision::BodyDetectorConfig&)>, std::string>> cases{
      {[](vision::BodyDetectorConfig& c) { c.min_cluster_size = 0; }, "min_cluster_size"},
      {[](vision::BodyDetectorConfig& c) { c.min_motion_px = -1.0; }, "min_motion_px"},
      {[](vision::BodyDetectorConfig& c) { c.min_motion_px = std::nan(""); }, "min_motion_px"},
      {[](vision::BodyDetectorConfig& c) { c.matching.ratio = 2.0; }, "matching.ratio"},
      {[](vision::BodyDetectorConfig& c) { c.mean_shift.position_bandwidth_px = 0.0; },
       "mean_shift.position_bandwidth_px"},
  };
  for (const auto& c : cases) {
    vision::BodyDetectorConfig config;
    c.first(config);
    try {
      vision::BodyDetector detector(config);
      ADD_FAILURE() << "no exception for " << c.second;
    } catch (const vision::ConfigError& e) {
      EXPECT_EQ(e.parameter(), c.second) << e.what();
      EXPECT_NE(std::string(e.what()).find("must be"), std::string::npos) << "states the allowed range";
    }
  }
  EXPECT_NO_THROW(vision::BodyDetector{vision::BodyDetectorConfig()});
}

TEST(BodyDetector, FindsTheMovingGroupAmongStaticFeatures) {
  const SyntheticPair pair = syntheticPair(1);
  const vision::BodyResult r = vision::BodyDetector().detect(pair.before, pair.after);
  ASSERT_TRUE(r.found) << r.reason;
  EXPECT_TRUE(r.reason.empty());
  EXPECT_EQ(r.member_indices, pair.body_after);
  EXPECT_NEAR(r.position.x, pair.body_centroid_after.x, 1e-3);
  EXPECT_NEAR(r.position.y, pair.body_centroid_after.y, 1e-3);
  EXPECT_NEAR(r.mean_displacement_px.x, 6.0, 1e-4);
  EXPECT_NEAR(r.mean_displacement_px.y, -2.0, 1e-4);
  EXPECT_NEAR(r.mean_displacement_norm_px, std::hypot(6.0, 2.0), 1e-4);
  const int static_count = static_cast<int>(pair.before.size()) - 40 - 5;
  EXPECT_EQ(r.matched_count, 40 + static_count);
  EXPECT_EQ(r.unmatched_count, 10);
  EXPECT_EQ(r.unmatched_after_indices, pair.appeared_after);
  EXPECT_EQ(r.unmatched_before_indices.size(), 5u);
  EXPECT_EQ(r.matches.size(), static_cast<std::size_t>(r.matched_count));
  EXPECT_EQ(r.cluster_count, 1);  // the motion gate keeps the static features out of the clustering
  ASSERT_EQ(r.member_before_indices.size(), r.member_indices.size());
  for (int b : r.member_before_indices) EXPECT_LT(b, 40) << "the body features come first in the before frame";
}

TEST(BodyDetector, WithoutTheMotionGateThePaperClustersEverythingAndFindsTheSameBody) {
  const SyntheticPair pair = syntheticPair(1);
  vision::BodyDetectorConfig paper;
  paper.motion_gate_px = 0.0;
  const vision::BodyResult all = vision::BodyDetector(paper).detect(pair.before, pair.after);
  const vision::BodyResult gated = vision::BodyDetector().detect(pair.before, pair.after);
  ASSERT_TRUE(all.found) << all.reason;
  EXPECT_GE(all.cluster_count, 2);  // the static background forms clusters of its own
  EXPECT_EQ(all.member_indices, gated.member_indices);
  EXPECT_EQ(all.position, gated.position);
}

TEST(BodyDetector, MotionGateAboveMinMotionIsRefused) {
  vision::BodyDetectorConfig c;
  c.motion_gate_px = 2.0;
  try {
    c.validate();
    FAIL() << "no exception";
  } catch (const vision::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "motion_gate_px");
  }
}

TEST(BodyDetector, NothingMovedIsNotFound) {
  const SyntheticPair pair = syntheticPair(2, cv::Point2f(0.0f, 0.0f));
  const vision::BodyResult r = vision::BodyDetector().detect(pair.before, pair.after);
  EXPECT_FALSE(r.found);
  EXPECT_NE(r.reason.find("nothing moved"), std::string::npos) << r.reason;
  EXPECT_GT(r.matched_count, 300);
  EXPECT_EQ(r.unmatched_after_indices, pair.appeared_after) << "still reported for the noise store";
  const vision::BodyResult same = vision::BodyDetector().detect(pair.before, pair.before);
  EXPECT_FALSE(same.found);
}

TEST(BodyDetector, BadInputsGiveAReasonNeverAThrow) {
  const SyntheticPair pair = syntheticPair(3);
  const vision::BodyDetector detector;
  const auto expectNotFound = [&](const vision::FeatureSet& before, const vision::FeatureSet& after,
                                  const std::string& words) {
    vision::BodyResult r;
    EXPECT_NO_THROW(r = detector.detect(before, after));
    EXPECT_FALSE(r.found);
    EXPECT_NE(r.reason.find(words), std::string::npos) << "reason: '" << r.reason << "', expected '" << words << "'";
  };
  const vision::FeatureSet empty;
  expectNotFound(empty, empty, "no keypoints");
  expectNotFound(empty, pair.after, "before frame has no keypoints");
  expectNotFound(pair.before, empty, "after frame has no keypoints");

  vision::FeatureSet one;
  append(one, 10.0f, 10.0f, std::vector<float>(vision::kDescriptorSize, 1.0f));
  vision::FeatureSet one_moved = one;
  one_moved.keypoints[0].x += 5.0f;
  expectNotFound(one, one_moved, "min_cluster_size");

  vision::FeatureSet narrow = pair.after;
  narrow.descriptors = cv::Mat::zeros(static_cast<int>(narrow.size()), 64, CV_32F);
  expectNotFound(pair.before, narrow, "after frame: descriptors must be 128 wide, got 64");

  vision::FeatureSet short_rows = pair.before;
  short_rows.descriptors = short_rows.descriptors.rowRange(0, 10).clone();
  expectNotFound(short_rows, pair.after, "before frame: descriptor rows (10) do not match the keypoint count");

  vision::FeatureSet bytes = pair.before;
  bytes.descriptors.convertTo(bytes.descriptors, CV_8U);
  expectNotFound(bytes, pair.after, "CV_32F");

  vision::FeatureSet nan = pair.after;
  nan.keypoints[3].y = std::numeric_limits<float>::infinity();
  expectNotFound(pair.before, nan, "non-finite");
}

TEST(BodyDetector, IsDeterministic) {
  const SyntheticPair pair = syntheticPair(4);
  const vision::BodyDetector detector;
  const vision::BodyResult a = detector.detect(pair.before, pair.after);
  const vision::BodyResult b = detector.detect(pair.before, pair.after);
  EXPECT_EQ(a.found, b.found);
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.member_indices, b.member_indices);
}

TEST(BodyDetector, RenderedTexturedRectangleShiftedBetweenFramesIsTheBody) {
  // Background: a random texture. Body: a differently textured 160 x 120 px rectangle at (200, 150)
  // before and (206, 154) after, i.e. moved by (6, 4) px.
  const cv::Size frame(640, 480);
  const cv::Mat background = syntheticTexture(frame, 2024);
  const cv::Mat patch = syntheticTexture(cv::Size(160, 120), 77);
  const cv::Rect before_rect(200, 150, 160, 120), after_rect(206, 154, 160, 120);
  cv::Mat before_image = background.clone(), after_image = background.clone();
  patch.copyTo(before_image(before_rect));
  patch.copyTo(after_image(after_rect));

  vision::SiftExtractor sift;
  const vision::FeatureSet before = sift.extract(before_image);
  const vision::FeatureSet after = sift.extract(after_image);
  ASSERT_GT(before.size(), 500u);
  ASSERT_GT(after.size(), 500u);

  for (const auto kernel : {vision::MeanShiftKernel::kFlat, vision::MeanShiftKernel::kGaussian}) {
    vision::BodyDetectorConfig config;
    config.mean_shift.kernel = kernel;
    const vision::BodyResult r = vision::BodyDetector(config).detect(before, after);
    ASSERT_TRUE(r.found) << r.reason;
    EXPECT_TRUE(cv::Rect2d(after_rect).contains(r.position)) << "centroid " << r.position;
    EXPECT_NEAR(r.mean_displacement_px.x, 6.0, 0.5);
    EXPECT_NEAR(r.mean_displacement_px.y, 4.0, 0.5);
    ASSERT_GE(r.member_indices.size(), 20u);
    int inside = 0;
    for (int j : r.member_indices) {
      inside += cv::Rect2f(after_rect).contains(cv::Point2f(after.keypoints[j].x, after.keypoints[j].y)) ? 1 : 0;
    }
    EXPECT_GE(inside, static_cast<int>(0.95 * r.member_indices.size()));
    EXPECT_GT(r.matched_count, static_cast<int>(before.size() / 2));
  }
}

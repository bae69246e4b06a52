#include "visual_collision_learning/vision/body_tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace vision = visual_collision_learning::vision;

namespace {

/// A part of 30 features with distinct random descriptors, its reference point at the features' centroid.
vision::BodyModel syntheticModel() {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> d(0.0f, 1.0f);
  std::vector<vision::BodyModelEntry> entries(30);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    entries[i].position = {100.0 + 7.0 * static_cast<double>(i % 10), 50.0 + 9.0 * static_cast<double>(i / 10)};
    entries[i].angle_deg = 12.0 * static_cast<double>(i);
    entries[i].size = 4.0;
    for (float& v : entries[i].descriptor) v = 100.0f * d(rng);
  }
  return vision::BodyModel(entries, {131.5, 59.0}, 30.0);
}

/// The model's part moved by (dx, dy), as a frame.
vision::FeatureSet frameOf(const vision::BodyModel& model, double dx, double dy) {
  vision::FeatureSet f;
  f.descriptors = cv::Mat(static_cast<int>(model.size()), vision::kDescriptorSize, CV_32F);
  for (std::size_t i = 0; i < model.size(); ++i) {
    const vision::BodyModelEntry& e = model.entries()[i];
    vision::Keypoint k;
    k.x = static_cast<float>(e.position.x + dx);
    k.y = static_cast<float>(e.position.y + dy);
    k.size = static_cast<float>(e.size);
    k.angle = static_cast<float>(e.angle_deg);
    f.keypoints.push_back(k);
    std::copy(e.descriptor.begin(), e.descriptor.end(), f.descriptors.ptr<float>(static_cast<int>(i)));
  }
  return f;
}

TEST(BodyTracker, DisplacementIsTheReferencePointsMotionAcrossTheCommand) {
  vision::BodyTracker tracker(syntheticModel());
  const vision::TrackedBody b = tracker.track(1, frameOf(tracker.model(), 0, 0), 2, frameOf(tracker.model(), 12, -5));
  ASSERT_TRUE(b.found) << b.reason;
  EXPECT_NEAR(b.position.x, 143.5, 1e-6);
  EXPECT_NEAR(b.position.y, 54.0, 1e-6);
  EXPECT_NEAR(b.displacement.x, 12.0, 1e-6);
  EXPECT_NEAR(b.displacement.y, -5.0, 1e-6);
  EXPECT_EQ(b.members.size(), 30u);
  EXPECT_DOUBLE_EQ(b.confidence, 1.0);
}

TEST(BodyTracker, EachFrameIsLocalizedOnceByItsStamp) {
  vision::BodyTracker tracker(syntheticModel());
  tracker.track(1, frameOf(tracker.model(), 0, 0), 2, frameOf(tracker.model(), 10, 0));
  // Stamp 2 is the next command's before frame: its cached localization is used, not the (other) features given.
  const vision::TrackedBody b = tracker.track(2, frameOf(tracker.model(), 50, 50), 3, frameOf(tracker.model(), 20, 0));
  ASSERT_TRUE(b.found);
  EXPECT_NEAR(b.displacement.x, 10.0, 1e-6);
  EXPECT_NEAR(b.displacement.y, 0.0, 1e-6);
}

TEST(BodyTracker, APartLostBeforeTheCommandKeepsItsPositionButIsNotFound) {
  vision::BodyTracker tracker(syntheticModel());
  const vision::TrackedBody b = tracker.track(1, vision::FeatureSet(), 2, frameOf(tracker.model(), 3, 4));
  EXPECT_FALSE(b.found);
  EXPECT_NE(b.reason.find("before the command"), std::string::npos) << b.reason;
  EXPECT_NEAR(b.position.x, 134.5, 1e-6);  // the after frame alone gives the point
  EXPECT_EQ(b.displacement, cv::Point2d(0, 0));
  const vision::TrackedBody lost = tracker.track(2, frameOf(tracker.model(), 3, 4), 3, vision::FeatureSet());
  EXPECT_FALSE(lost.found);
  EXPECT_NE(lost.reason.find("after the command"), std::string::npos) << lost.reason;
}

}  // namespace

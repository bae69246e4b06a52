#include "visual_collision_learning/vision/body_probe_detector.h"

#include "visual_collision_learning/vision/config_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace vision = visual_collision_learning::vision;

namespace {

void append(vision::FeatureSet& set, float x, float y, const cv::Mat& descriptor) {
  vision::Keypoint k;
  k.x = x;
  k.y = y;
  k.size = 6.0f;
  set.keypoints.push_back(k);
  set.descriptors.push_back(descriptor);
}

/// A probe's frames: a 6 x 5 block of "body" features 10 px apart at x 300..350, y 200..240 moves by (6, -2) px;
/// 48 static features on a 80 px lattice stay put; the after frame has 3 features more, which match nothing.
/// Descriptors are random in [0, 100) per value, identical before and after.
struct ProbeFrames {
  vision::FeatureSet before, after;
  cv::Point2d body_after{0.0, 0.0};  ///< centroid of the body block in the after frame: (331, 218) px
  std::vector<int> appeared;         ///< after indices of the extra features
};

ProbeFrames probeFrames() {
  cv::RNG rng(7);
  ProbeFrames f;
  auto descriptor = [&rng] {
    cv::Mat d(1, vision::kDescriptorSize, CV_32F);
    rng.fill(d, cv::RNG::UNIFORM, 0.0f, 100.0f);
    return d;
  };
  for (int r = 0; r < 5; ++r) {
    for (int c = 0; c < 6; ++c) {
      const cv::Mat d = descriptor();
      append(f.before, 300.0f + 10.0f * c, 200.0f + 10.0f * r, d);
      append(f.after, 306.0f + 10.0f * c, 198.0f + 10.0f * r, d);
    }
  }
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 8; ++c) {
      const cv::Mat d = descriptor();
      const float x = 20.0f + 80.0f * c, y = 20.0f + 80.0f * r;
      if (x > 280.0f && x < 380.0f && y > 180.0f && y < 260.0f) continue;  // the body's area stays free
      append(f.before, x, y, d);
      append(f.after, x, y, d);
    }
  }
  for (int k = 0; k < 3; ++k) {
    f.appeared.push_back(static_cast<int>(f.after.size()));
    append(f.after, 50.0f + 200.0f * k, 450.0f, descriptor());
  }
  // Mean of x = 306 + 10 * (0..5) and y = 198 + 10 * (0..4).
  f.body_after = cv::Point2d(331.0, 218.0);
  return f;
}

vision::BodyProbeDetectorConfig configWithPlainCompared() {
  vision::BodyProbeDetectorConfig c;
  c.max_joint_step_rad = 0.2;
  vision::BodyDetectorConfig plain;
  plain.matching.strategy = vision::MatchStrategy::kPlain;
  plain.matching.search_radius_px = 0.0;
  c.compare.push_back(plain);
  return c;
}

vision::StepInfo stepWith(double dq1, double dq2) {
  vision::StepInfo s;
  s.dq_commanded = Eigen::Vector2d(dq1, dq2);
  return s;
}

}  // namespace

TEST(BodyProbeDetector, ConfigOutOfRangeNamesTheParameter) {
  vision::BodyProbeDetectorConfig c;
  for (double bad : {0.0, -0.1, M_PI + 1e-9, std::nan("")}) {
    c.max_joint_step_rad = bad;
    try {
      vision::BodyProbeDetector d(c);
      ADD_FAILURE() << "no exception for " << bad;
    } catch (const vision::ConfigError& e) {
      EXPECT_EQ(e.parameter(), "max_joint_step");
    }
  }
  c.max_joint_step_rad = M_PI;  // included
  EXPECT_NO_THROW(vision::BodyProbeDetector{c});
  c.compare.resize(2);
  c.compare[1].matching.ratio = 1.5;
  try {
    vision::BodyProbeDetector d(c);
    FAIL() << "no exception";
  } catch (const vision::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "compare[1].matching.ratio");
    EXPECT_EQ(std::string(e.what()), "compare[1].matching.ratio: must be in (0, 1], got 1.5");
  }
}

TEST(BodyProbeDetector, SmallCommandsAreProbes) {
  const vision::BodyProbeDetector d(configWithPlainCompared());  // max_joint_step 0.2 rad
  EXPECT_TRUE(d.isProbe(stepWith(0.0, 0.0)));
  EXPECT_TRUE(d.isProbe(stepWith(0.2, -0.2)));  // the limit is included
  EXPECT_TRUE(d.isProbe(stepWith(-0.1, 0.15)));
  EXPECT_FALSE(d.isProbe(stepWith(0.0, -0.21)));
  EXPECT_FALSE(d.isProbe(stepWith(0.35, 0.0)));
}

TEST(BodyProbeDetector, PrimaryAndComparedDetectorsFindTheMovedBlock) {
  const ProbeFrames f = probeFrames();
  const vision::BodyProbeDetector d(configWithPlainCompared());
  ASSERT_EQ(d.detectorCount(), 2u);
  const vision::ProbeDetection primary = d.detect(0, f.before, f.after);
  EXPECT_EQ(primary.matcher, "ratio_mutual");
  ASSERT_TRUE(primary.body.found) << primary.body.reason;
  EXPECT_EQ(primary.body.member_indices.size(), 30u);
  EXPECT_NEAR(primary.body.position.x, f.body_after.x, 1e-4);
  EXPECT_NEAR(primary.body.position.y, f.body_after.y, 1e-4);
  EXPECT_NEAR(primary.body.mean_displacement_px.x, 6.0, 1e-4);
  EXPECT_NEAR(primary.body.mean_displacement_px.y, -2.0, 1e-4);
  EXPECT_EQ(primary.body.unmatched_after_indices, f.appeared);
  EXPECT_GE(primary.processing_ms, 0.0);

  const vision::ProbeDetection plain = d.detect(1, f.before, f.after);
  EXPECT_EQ(plain.matcher, "plain");
  ASSERT_TRUE(plain.body.found) << plain.body.reason;
  EXPECT_NEAR(plain.body.position.x, f.body_after.x, 1e-4);
  EXPECT_EQ(plain.body.unmatched_after_indices, f.appeared);

  EXPECT_THROW(d.detect(2, f.before, f.after), std::out_of_range);
}

TEST(BodyProbeDetector, PrimaryDetectionIsTheConfiguredDetectors) {
  const ProbeFrames f = probeFrames();
  vision::BodyProbeDetectorConfig c = configWithPlainCompared();
  c.primary.min_cluster_size = 31;  // one more than the block: no body
  const vision::BodyProbeDetector d(c);
  const vision::ProbeDetection primary = d.detect(0, f.before, f.after);
  EXPECT_FALSE(primary.body.found);
  EXPECT_FALSE(primary.body.reason.empty());
  EXPECT_EQ(primary.body.reason, vision::BodyDetector(c.primary).detect(f.before, f.after).reason);
  // The compared detector keeps its own config, with the default min_cluster_size of 5.
  EXPECT_TRUE(d.detect(1, f.before, f.after).body.found);
}

TEST(BodyProbeDetector, BadFramesGiveAReasonNeverAThrow) {
  const ProbeFrames f = probeFrames();
  const vision::BodyProbeDetector d(configWithPlainCompared());
  vision::FeatureSet bad = f.after;
  bad.descriptors = cv::Mat::zeros(static_cast<int>(bad.size()), 64, CV_32F);
  vision::ProbeDetection r;
  EXPECT_NO_THROW(r = d.detect(0, f.before, bad));
  EXPECT_FALSE(r.body.found);
  EXPECT_NE(r.body.reason.find("after frame"), std::string::npos) << r.body.reason;
}

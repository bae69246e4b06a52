#include "visual_collision_learning/evaluation/body_evaluation.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vcl = visual_collision_learning::evaluation;

namespace {

/// 100 x 80 labels with a link-2 bar over columns 40..59 and rows 30..39.
cv::Mat barLabels() {
  cv::Mat labels(80, 100, CV_8UC1, cv::Scalar(0));
  labels(cv::Rect(40, 30, 20, 10)).setTo(2);
  return labels;
}

}  // namespace

TEST(JudgeBody, OnNearAndFar) {
  const cv::Mat labels = barLabels();
  vcl::BodyVerdict on = vcl::judgeBody(labels, true, {45.2, 33.7}, 15);
  EXPECT_TRUE(on.on_link);
  EXPECT_TRUE(on.near_link);
  EXPECT_EQ(on.distance_px, 0.0);
  // 10 px left of the bar's first column (40): near, not on.
  vcl::BodyVerdict near = vcl::judgeBody(labels, true, {30.0, 35.0}, 15);
  EXPECT_FALSE(near.on_link);
  EXPECT_TRUE(near.near_link);
  EXPECT_DOUBLE_EQ(near.distance_px, 10.0);
  vcl::BodyVerdict far = vcl::judgeBody(labels, true, {10.0, 70.0}, 15);
  EXPECT_FALSE(far.on_link);
  EXPECT_FALSE(far.near_link);
}

TEST(JudgeBody, NotFoundIsNeitherAndNaNIsSafe) {
  const cv::Mat labels = barLabels();
  EXPECT_FALSE(vcl::judgeBody(labels, false, {45, 35}, 15).near_link);
  EXPECT_FALSE(vcl::judgeBody(labels, true, {std::nan(""), 35}, 15).near_link);
  EXPECT_FALSE(vcl::judgeBody(labels, true, {-500, 9000}, 15).near_link);
}

TEST(HandMatching, CountsSuccessNoMatchAndWrong) {
  // Camera at the origin looking along +z (optical = world), fx = fy = 100, c = (50, 40).
  vcl::HandMatchInput in;
  in.camera = {100, 100, 50, 40, 100, 80, Eigen::Isometry3d::Identity()};
  in.before_labels = barLabels();
  in.before_depth = cv::Mat(80, 100, CV_32FC1, cv::Scalar(2.0f));
  // Link 2 starts at world (0, -0.1, 2) (pixel (50, 35)) along +x; 0.2 m long, so the hand is x in [0.1, 0.2],
  // pixels u in [55, 60). It moves 0.02 m along +y between the frames: +1 px in v.
  in.link2_before.translation() = Eigen::Vector3d(0.0, -0.1, 2.0);
  in.link2_after.translation() = Eigen::Vector3d(0.0, -0.08, 2.0);
  in.link2_length = 0.2;
  in.before_points = {{56, 35}, {57, 36}, {58, 37}, {45, 35}, {10, 10}};
  in.after_points = {{56, 36}, {30, 30}, {58, 38}};
  in.matches = {{0, 0}, {1, 1}, {3, 2}};  // 0 right, 1 wrong, 2 unmatched; 3 is proximal, 4 background
  const vcl::HandMatchCounts c = vcl::evaluateHandMatching(in);
  EXPECT_EQ(c.features, 3);
  EXPECT_EQ(c.success, 1);
  EXPECT_EQ(c.wrong, 1);
  EXPECT_EQ(c.no_match, 1);
  // Points 0 and 2 went to after keypoints (56, 36) and (58, 38); point 1 went to (57, 37), 1.4 px from
  // (56, 36): re-detected as far as a 3 px tolerance can tell, though matched to (30, 30).
  EXPECT_EQ(c.repeatable, 3);
}

TEST(HandMatching, SkipsPointsWithoutDepth) {
  vcl::HandMatchInput in;
  in.camera = {100, 100, 50, 40, 100, 80, Eigen::Isometry3d::Identity()};
  in.before_labels = barLabels();
  in.before_depth = cv::Mat(80, 100, CV_32FC1, cv::Scalar(std::nanf("")));
  in.link2_before.translation() = Eigen::Vector3d(0.0, -0.1, 2.0);
  in.link2_after = in.link2_before;
  in.link2_length = 0.2;
  in.before_points = {{56, 35}};
  EXPECT_EQ(vcl::evaluateHandMatching(in).features, 0);
}

TEST(HandMatching, AMatchOneAndAHalfPixelsOffIsRightAtTwoAndThreePixelsAndWrongAtOne) {
  vcl::HandMatchInput in;
  in.camera = {100, 100, 50, 40, 100, 80, Eigen::Isometry3d::Identity()};
  in.before_labels = barLabels();
  in.before_depth = cv::Mat(80, 100, CV_32FC1, cv::Scalar(2.0f));
  // The hand as above, standing still: each point's true after position is its before position.
  in.link2_before.translation() = Eigen::Vector3d(0.0, -0.1, 2.0);
  in.link2_after = in.link2_before;
  in.link2_length = 0.2;
  in.before_points = {{56, 35}, {57, 37}};
  in.after_points = {{57.5f, 35}, {57, 37.5f}};
  in.matches = {{0, 0}};  // 1.5 px off; point 1 unmatched, though SIFT re-detected it 0.5 px off
  const std::vector<vcl::HandMatchCounts> at = vcl::evaluateHandMatching(in, {1.0, 2.0, 3.0});
  ASSERT_EQ(at.size(), 3u);
  EXPECT_EQ(at[0].features, 2);
  EXPECT_EQ(at[0].success, 0);
  EXPECT_EQ(at[0].wrong, 1);
  EXPECT_EQ(at[0].no_match, 1);
  EXPECT_EQ(at[0].repeatable, 1);  // only point 1's re-detection is within 1 px
  for (int k : {1, 2}) {
    EXPECT_EQ(at[k].features, 2) << k;
    EXPECT_EQ(at[k].success, 1) << k;
    EXPECT_EQ(at[k].wrong, 0) << k;
    EXPECT_EQ(at[k].no_match, 1) << k;
    EXPECT_EQ(at[k].repeatable, 2) << k;
  }
  // The single-tolerance form is the same count at in.tolerance_px.
  in.tolerance_px = 1.0;
  EXPECT_EQ(vcl::evaluateHandMatching(in).wrong, 1);
  in.tolerance_px = 2.0;
  EXPECT_EQ(vcl::evaluateHandMatching(in).success, 1);
  EXPECT_TRUE(vcl::evaluateHandMatching(in, {}).empty());
}

#include "visual_collision_learning/vision/debug_drawer.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace vision = visual_collision_learning::vision;

namespace {

vision::FeatureSet keypointsAt(const std::vector<cv::Point2f>& points, float size) {
  vision::FeatureSet set;
  set.descriptors = cv::Mat::zeros(static_cast<int>(points.size()), vision::kDescriptorSize, CV_32F);
  for (const cv::Point2f& p : points) {
    vision::Keypoint k;
    k.x = p.x;
    k.y = p.y;
    k.size = size;
    set.keypoints.push_back(k);
  }
  return set;
}

vision::DebugDrawStyle plainStyle() {
  vision::DebugDrawStyle style;
  style.thickness = 2;
  return style;
}

}  // namespace

TEST(DebugDrawer, MatchedBlueUnmatchedRedSizedByScale) {
  const cv::Mat black(100, 200, CV_8UC3, cv::Scalar(0, 0, 0));
  // Size 20 px: circles of radius 10 around (50, 50) (matched) and (150, 50) (unmatched).
  const vision::FeatureSet f = keypointsAt({{50, 50}, {150, 50}}, 20.0f);
  vision::BodyResult body;
  body.unmatched_after_indices = {1};
  const std::vector<bool> matched = vision::matchedAfterFlags(f.size(), body);
  EXPECT_EQ(matched, (std::vector<bool>{true, false}));
  const cv::Mat out = vision::drawBodyDebugImage(black, f, matched, body, plainStyle());
  ASSERT_EQ(out.type(), CV_8UC3);
  ASSERT_EQ(out.size(), black.size());
  const cv::Vec3b blue = out.at<cv::Vec3b>(50, 60);  // on the circle: (row 50, column 50 + 10)
  EXPECT_GT(blue[2], 150);
  EXPECT_LT(blue[0], 50);
  const cv::Vec3b red = out.at<cv::Vec3b>(60, 150);
  EXPECT_GT(red[0], 150);
  EXPECT_LT(red[2], 50);
  EXPECT_EQ(out.at<cv::Vec3b>(50, 50), cv::Vec3b(0, 0, 0)) << "circles are outlines";
  EXPECT_EQ(out.at<cv::Vec3b>(50, 75), cv::Vec3b(0, 0, 0)) << "radius is size / 2";
  EXPECT_EQ(black.at<cv::Vec3b>(50, 60), cv::Vec3b(0, 0, 0)) << "the input is left alone";
}

TEST(DebugDrawer, BodyClusterOutlinedAndCentroidMarked) {
  const cv::Mat gray(200, 200, CV_8UC1, cv::Scalar(0));
  const vision::FeatureSet f = keypointsAt({{60, 60}, {140, 60}, {140, 140}, {60, 140}, {10, 190}}, 4.0f);
  vision::BodyResult body;
  body.found = true;
  body.member_indices = {0, 1, 2, 3};
  body.position = cv::Point2d(100, 100);
  const cv::Mat out = vision::drawBodyDebugImage(gray, f, std::vector<bool>(5, true), body, plainStyle());
  ASSERT_EQ(out.type(), CV_8UC3);
  const cv::Vec3b centre = out.at<cv::Vec3b>(103, 103);  // inside the green dot, off the black cross
  EXPECT_EQ(centre, cv::Vec3b(0, 255, 0));
  const cv::Vec3b hull = out.at<cv::Vec3b>(60, 100);  // on the hull's top edge
  EXPECT_GT(hull[0], 150);
  EXPECT_GT(hull[1], 150);
  EXPECT_LT(hull[2], 80);
}

TEST(DebugDrawer, BadInputsThrow) {
  const vision::FeatureSet f = keypointsAt({{5, 5}}, 4.0f);
  const vision::BodyResult body;
  EXPECT_THROW(vision::drawBodyDebugImage(cv::Mat(), f, {true}, body), std::invalid_argument);
  EXPECT_THROW(vision::drawBodyDebugImage(cv::Mat(10, 10, CV_8UC3), f, {true, false}, body), std::invalid_argument);
  EXPECT_THROW(vision::drawBodyDebugImage(cv::Mat(10, 10, CV_32FC1), f, {true}, body), std::invalid_argument);
  EXPECT_NO_THROW(vision::drawBodyDebugImage(cv::Mat(10, 10, CV_8UC4, cv::Scalar::all(0)), f, {true}, body));
}

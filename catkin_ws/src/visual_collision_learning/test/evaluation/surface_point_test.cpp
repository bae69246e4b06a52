#include "visual_collision_learning/evaluation/surface_point.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vcl = visual_collision_learning;
namespace ev = vcl::evaluation;

namespace {

/// 100 x 80 px, f = 100 px, c = (50, 40), its optical frame 1 m below the world origin, axes as world's: a pixel
/// at depth z sees world ((u - 50) z / 100, (v - 40) z / 100, z - 1).
vcl::sim::PinholeCamera camera() {
  vcl::sim::PinholeCamera c;
  c.width = 100;
  c.height = 80;
  c.fx = c.fy = 100;
  c.cx = 50;
  c.cy = 40;
  c.world_from_optical.translation() = Eigen::Vector3d(0, 0, -1);
  return c;
}

/// Link 1 over columns 0..49, link 2 over 50..89, an obstacle (label 10) over 90..99; depth 2 m everywhere.
cv::Mat labels() {
  cv::Mat l(80, 100, CV_8UC1, cv::Scalar(0));
  l(cv::Rect(0, 0, 50, 80)).setTo(1);
  l(cv::Rect(50, 0, 40, 80)).setTo(2);
  l(cv::Rect(90, 0, 10, 80)).setTo(10);
  return l;
}

cv::Mat depth(float z) { return cv::Mat(80, 100, CV_32FC1, cv::Scalar(z)); }

}  // namespace

TEST(SurfacePointUnder, BackProjectsTheSubPixelPositionAtTheRoundedPixelsDepth) {
  // (70.4, 30.2) rounds to (70, 30): link 2, 2 m. World: (20.4 * 2 / 100, -9.8 * 2 / 100, 2 - 1).
  const auto s = ev::surfacePointUnder(camera(), labels(), depth(2.0f), Eigen::Vector2d(70.4, 30.2));
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->link, 2);
  EXPECT_NEAR(s->world.x(), 0.408, 1e-12);
  EXPECT_NEAR(s->world.y(), -0.196, 1e-12);
  EXPECT_NEAR(s->world.z(), 1.0, 1e-12);
  // 49.4 rounds to 49: link 1.
  EXPECT_EQ(ev::surfacePointUnder(camera(), labels(), depth(2.0f), Eigen::Vector2d(49.4, 10))->link, 1);
}

TEST(SurfacePointUnder, NoneOffTheArmWithoutDepthOrOutside) {
  const cv::Mat l = labels();
  cv::Mat background = l.clone();
  background.setTo(0);
  EXPECT_FALSE(ev::surfacePointUnder(camera(), background, depth(2.0f), Eigen::Vector2d(70, 30)).has_value());
  EXPECT_FALSE(ev::surfacePointUnder(camera(), l, depth(2.0f), Eigen::Vector2d(95, 30)).has_value());  // obstacle
  EXPECT_FALSE(ev::surfacePointUnder(camera(), l, depth(std::nanf("")), Eigen::Vector2d(70, 30)).has_value());
  EXPECT_FALSE(ev::surfacePointUnder(camera(), l, depth(0.0f), Eigen::Vector2d(70, 30)).has_value());
  EXPECT_FALSE(ev::surfacePointUnder(camera(), l, depth(2.0f), Eigen::Vector2d(-0.6, 30)).has_value());
  EXPECT_FALSE(ev::surfacePointUnder(camera(), l, depth(2.0f), Eigen::Vector2d(99.6, 30)).has_value());
  EXPECT_FALSE(ev::surfacePointUnder(camera(), l, depth(2.0f), Eigen::Vector2d(70, NAN)).has_value());
  // Depth smaller than the labels: outside the depth image is outside.
  EXPECT_FALSE(ev::surfacePointUnder(camera(), l, cv::Mat(10, 10, CV_32FC1, cv::Scalar(2.0f)),
                                     Eigen::Vector2d(70, 30)).has_value());
}

TEST(MaterialPointUnder, CarriesThePointIntoItsLinksFrame) {
  // Link 2's frame: origin at world (0.3, 0, 1), x along world +y (rotated 90 deg about z). The point seen at
  // (70, 40) is world (0.4, 0, 1): 0.1 m along world +x from the origin, i.e. -0.1 along the link's y.
  Eigen::Isometry3d link1 = Eigen::Isometry3d::Identity(), link2 = Eigen::Isometry3d::Identity();
  link2.translation() = Eigen::Vector3d(0.3, 0, 1);
  link2.rotate(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  link1.translation() = Eigen::Vector3d(0, 0, 1);
  const auto p = ev::materialPointUnder(camera(), labels(), depth(2.0f), Eigen::Vector2d(70, 40), link1, link2);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->link, 2);
  EXPECT_NEAR(p->in_link.x(), 0.0, 1e-12);
  EXPECT_NEAR(p->in_link.y(), -0.1, 1e-12);
  EXPECT_NEAR(p->in_link.z(), 0.0, 1e-12);
  // Seen at (30, 40) (link 1): world (-0.4, 0, 1), link 1's frame only translated.
  const auto q = ev::materialPointUnder(camera(), labels(), depth(2.0f), Eigen::Vector2d(30, 40), link1, link2);
  ASSERT_TRUE(q.has_value());
  EXPECT_EQ(q->link, 1);
  EXPECT_NEAR((q->in_link - Eigen::Vector3d(-0.4, 0, 0)).norm(), 0.0, 1e-12);
  cv::Mat background(80, 100, CV_8UC1, cv::Scalar(0));
  EXPECT_FALSE(
      ev::materialPointUnder(camera(), background, depth(2.0f), Eigen::Vector2d(70, 40), link1, link2).has_value());
}

#include "visual_collision_learning/collision/depth_geometry.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "synthetic_depth_scene.h"

namespace collision = visual_collision_learning::collision;
namespace vision = visual_collision_learning::vision;
using namespace collision::testing;

TEST(DepthImage, BackProjectsTheMedianOfTheValidDepthsAround) {
  collision::DepthImage d = tableDepth();
  const Eigen::Vector3d p(0.05, -0.02, 0.9);
  const Eigen::Vector2d px = put(d, p, 1);  // a 3 x 3 patch at 0.9 m on the table at 1 m
  const auto at = d.pointAt(px.x(), px.y());
  ASSERT_TRUE(at);
  EXPECT_LT((*at - p).norm(), 1e-6);
  // In a 5 x 5 window 9 of 25 are at 0.9: the median is the table's.
  EXPECT_NEAR(d.pointAt(px.x(), px.y(), 2)->z(), kTable, 1e-6);
  // Invalid depths are skipped, not averaged in.
  const int u = static_cast<int>(std::lround(px.x())), v = static_cast<int>(std::lround(px.y()));
  d.depth_m[static_cast<std::size_t>(v * kWidth + u)] = std::nanf("");
  EXPECT_FALSE(d.pointAt(px.x(), px.y(), 0));
  EXPECT_NEAR(d.pointAt(px.x(), px.y(), 1)->z(), 0.9, 1e-6);
  EXPECT_FALSE(d.pointAt(-3.0, 10.0));
  EXPECT_FALSE(d.pointAt(10.0, kHeight + 1.0));
  EXPECT_FALSE(d.pointAt(std::nan(""), 10.0));
  EXPECT_FALSE(d.pointAt(1e300, 10.0));  // never converted to a pixel index
  EXPECT_FALSE(d.pointAt(10.0, -1e300));
}

TEST(DepthImage, SaysWhatMakesItUnusable) {
  EXPECT_EQ(tableDepth().validationError(), "");
  collision::DepthImage d = tableDepth();
  d.depth_m.pop_back();
  EXPECT_NE(d.validationError().find("values for 320 x 240"), std::string::npos) << d.validationError();
  d = tableDepth();
  d.fx = 0.0;
  EXPECT_NE(d.validationError().find("focal"), std::string::npos);
  d = tableDepth();
  d.cy = std::nan("");
  EXPECT_NE(d.validationError().find("principal point"), std::string::npos);
  EXPECT_NE(collision::DepthImage().validationError().find("empty"), std::string::npos);
}

TEST(TablePlane, IsTheMajorityPlaneUnderABoxAndAnArm) {
  collision::DepthImage d = tableDepth();
  for (int v = 40; v < 140; ++v) {  // a box 12 cm tall over a sixth of the image
    for (int u = 180; u < 280; ++u) d.depth_m[static_cast<std::size_t>(v * kWidth + u)] = 0.88f;
  }
  for (int v = 150; v < 170; ++v) {  // an arm link, 3 cm
    for (int u = 20; u < 200; ++u) d.depth_m[static_cast<std::size_t>(v * kWidth + u)] = 0.97f;
  }
  double fraction = 0.0;
  const auto plane = collision::fitTablePlane(d, 8, 0.01, 1u, &fraction);
  ASSERT_TRUE(plane);
  EXPECT_LT((plane->normal - Eigen::Vector3d(0, 0, -1)).norm(), 1e-6);  // towards the camera
  EXPECT_NEAR(plane->offset, kTable, 1e-6);
  EXPECT_NEAR(plane->height(d.backProject(200, 60, 0.88)), 0.12, 1e-6);
  EXPECT_NEAR(fraction, 1.0 - (100.0 * 100 + 20.0 * 180) / (kWidth * kHeight), 0.02);
  // Seeded: the same image, the same plane.
  const auto again = collision::fitTablePlane(d, 8, 0.01, 1u);
  EXPECT_EQ(again->normal, plane->normal);
  EXPECT_EQ(again->offset, plane->offset);
}

TEST(TablePlane, NoneWithoutAPlaneHoldingHalfTheImage) {
  collision::DepthImage d = tableDepth();
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> z(0.5f, 1.5f);
  for (float& v : d.depth_m) v = z(rng);
  EXPECT_FALSE(collision::fitTablePlane(d, 8, 0.01, 1u));
  std::fill(d.depth_m.begin(), d.depth_m.end(), std::nanf(""));
  EXPECT_FALSE(collision::fitTablePlane(d, 8, 0.01, 1u));
  EXPECT_FALSE(collision::fitTablePlane(collision::DepthImage(), 8, 0.01, 1u));
}

namespace {

std::vector<Eigen::Vector3d> randomPoints(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng), 0.9 + 0.5 * u(rng));
  return p;
}

}  // namespace

TEST(RigidRansac, RecoversATurnAndAShiftDespiteOutliers) {
  std::mt19937 rng(7);
  const std::vector<Eigen::Vector3d> src = randomPoints(rng, 40);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d t(0.2, -0.05, 0.01);
  std::vector<Eigen::Vector3d> dst;
  for (const auto& p : src) dst.push_back(r * p + t);
  for (int i = 0; i < 12; ++i) dst[static_cast<std::size_t>(3 * i)] += Eigen::Vector3d(0.03, 0.02, -0.04);  // 30 % wrong
  const auto fit = collision::fitRigidRansac(src, dst, 300, 0.005, 4, 1u);
  ASSERT_TRUE(fit);
  EXPECT_LT((fit->rotation - r).norm(), 1e-9);
  EXPECT_LT((fit->translation - t).norm(), 1e-9);
  EXPECT_EQ(fit->inliers.size(), 28u);
  for (int i : fit->inliers) EXPECT_FALSE(i % 3 == 0 && i < 36) << "outlier " << i << " taken";
}

TEST(RigidRansac, AVetoedPoseOrTooFewAgreeingPairsIsNone) {
  std::mt19937 rng(8);
  const std::vector<Eigen::Vector3d> src = randomPoints(rng, 20);
  const Eigen::Matrix3d tipped = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  std::vector<Eigen::Vector3d> dst;
  for (const auto& p : src) dst.push_back(tipped * p);
  const Eigen::Vector3d up(0, 0, -1);
  const auto upright = [up](const Eigen::Matrix3d& rot) { return (rot * up).dot(up) >= std::cos(15.0 * M_PI / 180); };
  EXPECT_TRUE(collision::fitRigidRansac(src, dst, 200, 0.005, 4, 1u));
  EXPECT_FALSE(collision::fitRigidRansac(src, dst, 200, 0.005, 4, 1u, upright));
  // Every pair moved its own way: no 4 agree.
  std::vector<Eigen::Vector3d> scattered = randomPoints(rng, 20);
  EXPECT_FALSE(collision::fitRigidRansac(src, scattered, 300, 0.005, 4, 1u));
  EXPECT_FALSE(collision::fitRigidRansac({src[0], src[1]}, {src[0], src[1]}, 10, 0.005, 2, 1u));
  // Points along one line (an edge) agree with every turn about it: no pose.
  std::vector<Eigen::Vector3d> line, turned;
  const Eigen::Matrix3d about_line = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitX()).toRotationMatrix();
  for (int i = 0; i < 10; ++i) {
    line.emplace_back(0.01 * i, 0.0, 0.9);
    turned.push_back(about_line * line.back());
  }
  EXPECT_FALSE(collision::fitRigidRansac(line, turned, 300, 0.005, 4, 1u));
}

TEST(RigidRansac, RefusesMismatchedOrNonFiniteInput) {
  std::vector<Eigen::Vector3d> a(4, Eigen::Vector3d::Ones()), b(3, Eigen::Vector3d::Ones());
  EXPECT_THROW(collision::fitRigidRansac(a, b, 10, 0.005, 3, 1u), std::invalid_argument);
  b.push_back(Eigen::Vector3d(std::nan(""), 0, 0));
  EXPECT_THROW(collision::fitRigidRansac(a, b, 10, 0.005, 3, 1u), std::invalid_argument);
}

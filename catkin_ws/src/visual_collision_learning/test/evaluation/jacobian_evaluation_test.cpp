#include "visual_collision_learning/evaluation/jacobian_evaluation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

namespace vcl = visual_collision_learning;

namespace {

/// Central differences of the projection of a link point: what trueImageJacobian must equal.
Eigen::Matrix2d numericJacobian(const vcl::sim::ArmKinematics& k, const vcl::sim::PinholeCamera& cam, int link,
                                const Eigen::Vector3d& p, const Eigen::Vector2d& q) {
  Eigen::Matrix2d j;
  const double h = 1e-6;
  for (int c = 0; c < 2; ++c) {
    Eigen::Vector2d dq = Eigen::Vector2d::Zero();
    dq[c] = h;
    auto pixel = [&](const Eigen::Vector2d& qq) {
      const vcl::sim::ArmPoses poses = k.poses(qq);
      return Eigen::Vector2d(cam.project((link == 1 ? poses.link1 : poses.link2) * p).head<2>());
    };
    j.col(c) = (pixel(q + dq) - pixel(q - dq)) / (2 * h);
  }
  return j;
}

}  // namespace

TEST(TrueImageJacobian, EqualsFiniteDifferencesOfTheProjection) {
  const vcl::sim::SceneConfig scene;
  const vcl::sim::ArmKinematics k(scene.arm);
  const vcl::sim::StereoRig rig = vcl::sim::makeStereoRig(scene.camera);
  const Eigen::Vector2d q(0.3, 1.9);
  for (int link : {1, 2}) {
    const Eigen::Vector3d p(0.2, 0.01, 0.015);
    const Eigen::Matrix2d analytic = vcl::evaluation::trueImageJacobian(k, rig.left, link, p, q);
    EXPECT_LT((analytic - numericJacobian(k, rig.left, link, p, q)).norm(), 1e-4 * analytic.norm()) << "link " << link;
  }
}

TEST(TrueImageJacobian, Link1PointIgnoresJoint2AndHandWorkedValue) {
  const vcl::sim::SceneConfig scene;
  const vcl::sim::ArmKinematics k(scene.arm);
  const vcl::sim::StereoRig rig = vcl::sim::makeStereoRig(scene.camera);
  // q = 0: a point 0.2 m out along link 1 (z = 0) moves along +y at 0.2 m/rad; the camera looks straight
  // down from 0.85 m with image up = world +y, so v decreases by fy * 0.2 / 0.85 px/rad.
  const Eigen::Matrix2d j = vcl::evaluation::trueImageJacobian(k, rig.left, 1, Eigen::Vector3d(0.2, 0, 0), Eigen::Vector2d(0, 0));
  EXPECT_NEAR(j(0, 0), 0.0, 1e-9);
  EXPECT_NEAR(j(1, 0), -600.0 * 0.2 / 0.85, 1e-9);
  EXPECT_EQ(j(0, 1), 0.0);
  EXPECT_EQ(j(1, 1), 0.0);
}

TEST(RelativeError, IsTheFrobeniusRatio) {
  Eigen::Matrix2d t;
  t << 3, 0, 0, 4;
  Eigen::Matrix2d e = t;
  e(0, 0) += 0.5;
  EXPECT_DOUBLE_EQ(vcl::evaluation::relativeError(e, t), 0.5 / 5.0);
}

namespace {

/// The default scene's 640 x 480 view, all background except `label` at the pixel nearest to `px`; depth `z`.
std::pair<cv::Mat, cv::Mat> viewWith(const Eigen::Vector2d& px, int label, float z) {
  cv::Mat labels(480, 640, CV_8UC1, cv::Scalar(0));
  labels.at<std::uint8_t>(static_cast<int>(std::lround(px.y())), static_cast<int>(std::lround(px.x()))) =
      static_cast<std::uint8_t>(label);
  return {labels, cv::Mat(480, 640, CV_32FC1, cv::Scalar(z))};
}

}  // namespace

TEST(TrueJacobianSample, FollowsTheSurfacePointUnderTheBody) {
  const vcl::sim::SceneConfig scene;
  const vcl::sim::ArmKinematics k(scene.arm);
  const vcl::sim::PinholeCamera cam = vcl::sim::makeStereoRig(scene.camera).left;
  // After q = (0.1, 0), the body lies on link 1's top face (z = 0.015 m, 0.835 m from the camera) at world
  // (0.2, 0, 0.015). Carried back to q = 0 the point sits at 0.2 (cos 0.1, -sin 0.1): joint 1 moves it
  // perpendicular to its radius at 0.2 m/rad, i.e. by 0.2 (sin 0.1, cos 0.1) in world; seen from straight above
  // (u along +x, v along -y, 600 px at 0.835 m) that is J = 600 / 0.835 * 0.2 [(sin 0.1, 0), (-cos 0.1, 0)].
  const Eigen::Vector2d px = cam.project(Eigen::Vector3d(0.2, 0.0, 0.015)).head<2>();
  const auto [labels, depth] = viewWith(px, 1, 0.835f);
  const auto s = vcl::evaluation::trueJacobianSample(k, cam, labels, depth, px, Eigen::Vector2d(0, 0),
                                                     Eigen::Vector2d(0.1, 0));
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->q, Eigen::Vector2d(0, 0));
  EXPECT_NEAR(s->dq[0], 0.1, 1e-15);
  EXPECT_EQ(s->dq[1], 0.0);
  const double g = 600.0 / 0.835 * 0.2;
  EXPECT_NEAR(s->J(0, 0), g * std::sin(0.1), 1e-4);
  EXPECT_NEAR(s->J(1, 0), -g * std::cos(0.1), 1e-4);
  EXPECT_EQ(s->J(0, 1), 0.0);  // a point of link 1: joint 2 does not move it
  EXPECT_EQ(s->J(1, 1), 0.0);
}

TEST(TrueJacobianSample, NoneOffTheArmWithoutDepthOrOutsideTheImage) {
  const vcl::sim::SceneConfig scene;
  const vcl::sim::ArmKinematics k(scene.arm);
  const vcl::sim::PinholeCamera cam = vcl::sim::makeStereoRig(scene.camera).left;
  const Eigen::Vector2d px(300.2, 200.7), q(0.3, 1.5);
  const auto [background, depth] = viewWith(px, 0, 0.8f);
  EXPECT_FALSE(vcl::evaluation::trueJacobianSample(k, cam, background, depth, px, q, q).has_value());
  const auto [obstacle, depth2] = viewWith(px, 10, 0.8f);
  EXPECT_FALSE(vcl::evaluation::trueJacobianSample(k, cam, obstacle, depth2, px, q, q).has_value());
  const auto [link2, no_depth] = viewWith(px, 2, std::nanf(""));
  EXPECT_FALSE(vcl::evaluation::trueJacobianSample(k, cam, link2, no_depth, px, q, q).has_value());
  const auto [link2b, depth3] = viewWith(px, 2, 0.8f);
  EXPECT_TRUE(vcl::evaluation::trueJacobianSample(k, cam, link2b, depth3, px, q, q).has_value());
  EXPECT_FALSE(vcl::evaluation::trueJacobianSample(k, cam, link2b, depth3, Eigen::Vector2d(-3, 10), q, q).has_value());
  EXPECT_FALSE(
      vcl::evaluation::trueJacobianSample(k, cam, link2b, depth3, px, q, Eigen::Vector2d(NAN, 0)).has_value());
}

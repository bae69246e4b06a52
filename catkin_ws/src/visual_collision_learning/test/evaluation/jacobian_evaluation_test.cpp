#include "visual_collision_learning/evaluation/jacobian_evaluation.h"

#include <gtest/gtest.h>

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

#include "visual_collision_learning/sim/arm_kinematics.h"

#include <gtest/gtest.h>

#include <cmath>

using visual_collision_learning::sim::ArmConfig;
using visual_collision_learning::sim::ArmKinematics;
using visual_collision_learning::sim::ArmPoses;
using visual_collision_learning::sim::JointVector;

namespace {

constexpr double kTol = 1e-12;

/// Checks a pose against a hand-written position [m] and a rotation about +z by yaw [rad].
void expectPose(const Eigen::Isometry3d& pose, double x, double y, double z, double yaw) {
  EXPECT_NEAR(pose.translation().x(), x, kTol);
  EXPECT_NEAR(pose.translation().y(), y, kTol);
  EXPECT_NEAR(pose.translation().z(), z, kTol);
  const Eigen::Matrix3d expected = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(pose.linear().isApprox(expected, kTol)) << "rotation\n" << pose.linear() << "\nexpected\n" << expected;
}

}  // namespace

// Default arm: L1 = 0.30 m, L2 = 0.25 m, widths 0.06 / 0.05 m, thickness 0.03 m each.

TEST(ArmKinematics, ZeroPostureIsStretchedAlongX) {
  const ArmKinematics kinematics{ArmConfig()};
  const ArmPoses p = kinematics.poses(JointVector(0.0, 0.0));
  expectPose(p.link1, 0.0, 0.0, 0.0, 0.0);
  expectPose(p.link2, 0.30, 0.0, 0.0, 0.0);
  expectPose(p.tool, 0.55, 0.0, 0.0, 0.0);
}

TEST(ArmKinematics, FirstJointAt90DegreesPointsAlongY) {
  const ArmKinematics kinematics{ArmConfig()};
  const ArmPoses p = kinematics.poses(JointVector(M_PI / 2, 0.0));
  expectPose(p.link1, 0.0, 0.0, 0.0, M_PI / 2);
  expectPose(p.link2, 0.0, 0.30, 0.0, M_PI / 2);
  expectPose(p.tool, 0.0, 0.55, 0.0, M_PI / 2);
}

TEST(ArmKinematics, SecondJointAt90DegreesBendsLeft) {
  const ArmKinematics kinematics{ArmConfig()};
  const ArmPoses p = kinematics.poses(JointVector(0.0, M_PI / 2));
  expectPose(p.link1, 0.0, 0.0, 0.0, 0.0);
  expectPose(p.link2, 0.30, 0.0, 0.0, M_PI / 2);
  expectPose(p.tool, 0.30, 0.25, 0.0, M_PI / 2);
}

TEST(ArmKinematics, ObliquePosture) {
  // q = (30 deg, 60 deg): joint 2 at 0.3 (cos 30, sin 30) = (0.259808, 0.15); link 2 points along +y.
  const ArmKinematics kinematics{ArmConfig()};
  const ArmPoses p = kinematics.poses(JointVector(M_PI / 6, M_PI / 3));
  expectPose(p.link1, 0.0, 0.0, 0.0, M_PI / 6);
  expectPose(p.link2, 0.15 * std::sqrt(3.0), 0.15, 0.0, M_PI / 2);
  expectPose(p.tool, 0.15 * std::sqrt(3.0), 0.40, 0.0, M_PI / 2);
  EXPECT_NEAR(p.link2.translation().x(), 0.2598076211, 1e-9);
}

TEST(ArmKinematics, NegativeSecondJointFoldsBack) {
  // q = (90 deg, -90 deg): joint 2 at (0, 0.3), link 2 back along +x (yaw q1 + q2 = 0).
  const ArmKinematics kinematics{ArmConfig()};
  const ArmPoses p = kinematics.poses(JointVector(M_PI / 2, -M_PI / 2));
  expectPose(p.link2, 0.0, 0.30, 0.0, 0.0);
  expectPose(p.tool, 0.25, 0.30, 0.0, 0.0);
}

TEST(ArmKinematics, CustomLinkLengths) {
  ArmConfig config;
  config.link_length = {{0.5, 0.2}};
  const ArmKinematics kinematics(config);
  const ArmPoses p = kinematics.poses(JointVector(M_PI, M_PI / 2));
  expectPose(p.link2, -0.5, 0.0, 0.0, 1.5 * M_PI);
  expectPose(p.tool, -0.5, -0.2, 0.0, 1.5 * M_PI);
}

TEST(ArmKinematics, LinkBoxSizes) {
  const ArmKinematics kinematics{ArmConfig()};
  // Length + one width (half a width past each joint), width, thickness.
  const Eigen::Vector3d s1 = kinematics.linkBoxSize(0);
  const Eigen::Vector3d s2 = kinematics.linkBoxSize(1);
  EXPECT_NEAR(s1.x(), 0.36, kTol);
  EXPECT_NEAR(s1.y(), 0.06, kTol);
  EXPECT_NEAR(s1.z(), 0.03, kTol);
  EXPECT_NEAR(s2.x(), 0.30, kTol);
  EXPECT_NEAR(s2.y(), 0.05, kTol);
  EXPECT_NEAR(s2.z(), 0.03, kTol);
}

TEST(ArmKinematics, LinkBoxPosesAtZero) {
  const ArmKinematics kinematics{ArmConfig()};
  const JointVector q(0.0, 0.0);
  // Link 1 centred half-way along it in the arm plane; link 2 half-way along it, on top of link 1
  // (z = (0.03 + 0.03) / 2).
  expectPose(kinematics.linkBoxPose(q, 0), 0.15, 0.0, 0.0, 0.0);
  expectPose(kinematics.linkBoxPose(q, 1), 0.425, 0.0, 0.03, 0.0);
}

TEST(ArmKinematics, LinkBoxPosesBent) {
  const ArmKinematics kinematics{ArmConfig()};
  {
    const JointVector q(0.0, M_PI / 2);
    expectPose(kinematics.linkBoxPose(q, 0), 0.15, 0.0, 0.0, 0.0);
    expectPose(kinematics.linkBoxPose(q, 1), 0.30, 0.125, 0.03, M_PI / 2);
  }
  {
    const JointVector q(M_PI / 2, M_PI / 2);
    expectPose(kinematics.linkBoxPose(q, 0), 0.0, 0.15, 0.0, M_PI / 2);
    expectPose(kinematics.linkBoxPose(q, 1), -0.125, 0.30, 0.03, M_PI);
  }
}

TEST(ArmKinematics, LinkBoxesDoNotOverlapInZ) {
  ArmConfig config;
  config.link_thickness = {{0.04, 0.02}};
  const ArmKinematics kinematics(config);
  const double z2 = kinematics.linkBoxPose(JointVector(0.3, 1.0), 1).translation().z();
  // Link 1 spans [-0.02, 0.02]; link 2 centred at 0.03 spans [0.02, 0.04].
  EXPECT_NEAR(z2, 0.03, kTol);
  EXPECT_NEAR(z2 - 0.5 * kinematics.linkBoxSize(1).z(), 0.5 * kinematics.linkBoxSize(0).z(), kTol);
}

TEST(ArmKinematics, ClampIntoLimits) {
  const ArmKinematics kinematics{ArmConfig()};
  // Limits: q1 in [0, 50 deg], q2 in [50 deg, 150 deg].
  const JointVector low = kinematics.clamp(JointVector(-1.0, 0.1));
  EXPECT_EQ(low[0], 0.0);
  EXPECT_EQ(low[1], 0.872664625997);
  const JointVector high = kinematics.clamp(JointVector(5.0, 5.0));
  EXPECT_EQ(high[0], 0.872664625997);
  EXPECT_EQ(high[1], 2.617993877991);
  const JointVector inside = kinematics.clamp(JointVector(0.3, 1.2));
  EXPECT_EQ(inside[0], 0.3);
  EXPECT_EQ(inside[1], 1.2);
  const JointVector mixed = kinematics.clamp(JointVector(0.5, 3.0));
  EXPECT_EQ(mixed[0], 0.5);
  EXPECT_EQ(mixed[1], 2.617993877991);
}

TEST(ArmKinematics, WithinLimitsIncludesTheBounds) {
  const ArmKinematics kinematics{ArmConfig()};
  EXPECT_TRUE(kinematics.withinLimits(JointVector(0.3, 1.2)));
  EXPECT_TRUE(kinematics.withinLimits(JointVector(0.0, 0.872664625997)));
  EXPECT_TRUE(kinematics.withinLimits(JointVector(0.872664625997, 2.617993877991)));
  EXPECT_FALSE(kinematics.withinLimits(JointVector(-1e-9, 1.2)));
  EXPECT_FALSE(kinematics.withinLimits(JointVector(0.3, 2.617993877991 + 1e-9)));
  EXPECT_FALSE(kinematics.withinLimits(JointVector(0.3, 0.5)));
  EXPECT_FALSE(kinematics.withinLimits(JointVector(1.0, 1.2)));
  EXPECT_TRUE(kinematics.withinLimits(kinematics.clamp(JointVector(-3.0, 7.0))));
}

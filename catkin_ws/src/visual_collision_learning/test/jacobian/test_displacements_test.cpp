#include "visual_collision_learning/jacobian/test_displacements.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace jac = visual_collision_learning::jacobian;

TEST(TestDisplacements, DefaultsAreThePapersFour) {
  const auto dq = jac::defaultTestDisplacements();
  ASSERT_EQ(dq.size(), 4u);
  const double d1 = 5.0 * M_PI / 180.0;  // 0.0872664625997 rad
  const double d2 = 10.0 * M_PI / 180.0;
  EXPECT_DOUBLE_EQ(dq[0][0], d1);
  EXPECT_EQ(dq[0][1], 0.0);
  EXPECT_DOUBLE_EQ(dq[1][0], -d1);
  EXPECT_EQ(dq[1][1], 0.0);
  EXPECT_EQ(dq[2][0], 0.0);
  EXPECT_DOUBLE_EQ(dq[2][1], d2);
  EXPECT_EQ(dq[3][0], 0.0);
  EXPECT_DOUBLE_EQ(dq[3][1], -d2);
}

TEST(TestDisplacements, AxisDisplacementsAreSymmetric) {
  const auto dq = jac::axisTestDisplacements(0.1, 0.2);
  ASSERT_EQ(dq.size(), 4u);
  EXPECT_EQ(dq[0], Eigen::Vector2d(0.1, 0.0));
  EXPECT_EQ(dq[1], Eigen::Vector2d(-0.1, 0.0));
  EXPECT_EQ(dq[2], Eigen::Vector2d(0.0, 0.2));
  EXPECT_EQ(dq[3], Eigen::Vector2d(0.0, -0.2));
}

TEST(TestDisplacements, NonPositiveOrNonFiniteStepsThrow) {
  EXPECT_THROW(jac::axisTestDisplacements(0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(jac::axisTestDisplacements(0.1, -0.1), std::invalid_argument);
  EXPECT_THROW(jac::axisTestDisplacements(std::numeric_limits<double>::quiet_NaN(), 0.1), std::invalid_argument);
  EXPECT_THROW(jac::axisTestDisplacements(0.1, std::numeric_limits<double>::infinity()), std::invalid_argument);
}

TEST(TestDisplacements, NodeTestsTurnInwardAtTheJointLimits) {
  jac::JacobianGridSpec spec;  // 11 x 11 over [0, 50] x [50, 150] deg: nodes every 5 and 10 deg
  const double d1 = 5.0 * M_PI / 180.0, d2 = 10.0 * M_PI / 180.0;
  // An inner node: the paper's four tests unchanged.
  auto inner = jac::nodeTestDisplacements(spec, 5, 5, d1, d2);
  ASSERT_EQ(inner.size(), 4u);
  EXPECT_EQ(inner[0], Eigen::Vector2d(d1, 0.0));
  EXPECT_EQ(inner[1], Eigen::Vector2d(-d1, 0.0));
  EXPECT_EQ(inner[2], Eigen::Vector2d(0.0, d2));
  EXPECT_EQ(inner[3], Eigen::Vector2d(0.0, -d2));
  // The corner (0, 10): q1 on its lower limit, q2 on its upper one.
  auto corner = jac::nodeTestDisplacements(spec, 0, 10, d1, d2);
  EXPECT_EQ(corner[0], Eigen::Vector2d(d1, 0.0));
  EXPECT_EQ(corner[1], Eigen::Vector2d(d1 / 2, 0.0));   // -d1 would leave q1 >= 0
  EXPECT_EQ(corner[2], Eigen::Vector2d(0.0, -d2 / 2));  // +d2 would leave q2 <= 150 deg
  EXPECT_EQ(corner[3], Eigen::Vector2d(0.0, -d2));
  EXPECT_THROW(jac::nodeTestDisplacements(spec, 11, 0, d1, d2), std::out_of_range);
  EXPECT_THROW(jac::nodeTestDisplacements(spec, 0, 0, 0.0, d2), std::invalid_argument);
}

TEST(TestDisplacements, ATestSizeRoundedUpInItsSeventhDigitStillReachesTheLimitsNode) {
  // config/experiment.yaml writes 5 and 10 deg as 0.0872665 and 0.1745329 rad: the +tests of the nodes next to the
  // upper limits overshoot them by ~4e-8 rad, which must not turn them into half-size tests inward.
  const jac::JacobianGridSpec spec;
  const auto tests = jac::nodeTestDisplacements(spec, 9, 9, 0.0872665, 0.1745329);
  EXPECT_EQ(tests[0], Eigen::Vector2d(0.0872665, 0.0));
  EXPECT_EQ(tests[2], Eigen::Vector2d(0.0, 0.1745329));
  // A real overshoot still turns inward.
  EXPECT_EQ(jac::nodeTestDisplacements(spec, 9, 9, 0.0873, 0.1745329)[0], Eigen::Vector2d(-0.0873 / 2, 0.0));
}

#include "visual_collision_learning/jacobian/broyden_update.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

namespace jac = visual_collision_learning::jacobian;

namespace {

Eigen::Matrix2d mat(double a, double b, double c, double d) {
  Eigen::Matrix2d m;
  m << a, b, c, d;
  return m;
}

}  // namespace

TEST(BroydenUpdate, HandWorked) {
  // J = I, dq = (1, 0), dx = (3, 4), alpha = 0.5: J + 0.5 ((3, 4) - (1, 0)) (1, 0) = [[2, 0], [2, 1]].
  const Eigen::Matrix2d J =
      jac::broydenUpdate(Eigen::Matrix2d::Identity(), Eigen::Vector2d(1, 0), Eigen::Vector2d(3, 4), 0.5);
  EXPECT_EQ(J, mat(2, 0, 2, 1));
}

TEST(BroydenUpdate, FullStepSatisfiesTheSecantCondition) {
  const Eigen::Matrix2d J0 = mat(-300.0, -150.0, 180.0, 90.0);
  const Eigen::Vector2d dq(0.0436, -0.0873);  // 2.5 deg, -5 deg
  const Eigen::Vector2d dx(-7.5, 2.25);
  const Eigen::Matrix2d J1 = jac::broydenUpdate(J0, dq, dx, 1.0);
  EXPECT_LT((J1 * dq - dx).cwiseAbs().maxCoeff(), 1e-12);
  // Orthogonal to dq nothing changes.
  const Eigen::Vector2d orthogonal(dq[1], -dq[0]);
  EXPECT_LT((J1 * orthogonal - J0 * orthogonal).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(BroydenUpdate, PartialStepMovesThePredictionPartway) {
  const Eigen::Matrix2d J0 = mat(10, 0, 0, 10);
  const Eigen::Vector2d dq(0.1, 0.1), dx(3.0, -1.0);
  const Eigen::Matrix2d J1 = jac::broydenUpdate(J0, dq, dx, 0.25);
  // The prediction error shrinks by (1 - alpha).
  EXPECT_LT(((dx - J1 * dq) - 0.75 * (dx - J0 * dq)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(BroydenUpdate, TwoOrthogonalFullStepsRecoverTheTrueJacobian) {
  const Eigen::Matrix2d truth = mat(-312.5, -140.25, 187.75, 96.0);
  Eigen::Matrix2d J = Eigen::Matrix2d::Identity();
  const Eigen::Vector2d a(0.06, 0.08), b(-0.08, 0.06);  // orthogonal
  J = jac::broydenUpdate(J, a, truth * a, 1.0);
  J = jac::broydenUpdate(J, b, truth * b, 1.0);
  EXPECT_LT((J - truth).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(BroydenUpdate, TinyStepLeavesJUnchanged) {
  const Eigen::Matrix2d J0 = mat(1, 2, 3, 4);
  EXPECT_EQ(jac::broydenUpdate(J0, Eigen::Vector2d(1e-8, 0.0), Eigen::Vector2d(100, 100), 1.0), J0);
  EXPECT_EQ(jac::broydenUpdate(J0, Eigen::Vector2d::Zero(), Eigen::Vector2d(100, 100), 1.0), J0);
  EXPECT_EQ(jac::broydenUpdate(J0, Eigen::Vector2d::Zero(), Eigen::Vector2d(100, 100), 1.0, 0.0), J0);
  // Above a custom guard it updates.
  EXPECT_NE(jac::broydenUpdate(J0, Eigen::Vector2d(1e-8, 0.0), Eigen::Vector2d(100, 100), 1.0, 1e-9), J0);
  // alpha = 0: no change.
  EXPECT_EQ(jac::broydenUpdate(J0, Eigen::Vector2d(0.1, 0.0), Eigen::Vector2d(100, 100), 0.0), J0);
}

TEST(BroydenUpdate, RefusesBadInput) {
  const Eigen::Matrix2d J0 = mat(1, 2, 3, 4);
  const Eigen::Vector2d dq(0.1, 0.0), dx(1.0, 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(jac::broydenUpdate(J0, dq, dx, 1.5), std::invalid_argument);
  EXPECT_THROW(jac::broydenUpdate(J0, dq, dx, -0.1), std::invalid_argument);
  EXPECT_THROW(jac::broydenUpdate(J0, dq, dx, nan), std::invalid_argument);
  EXPECT_THROW(jac::broydenUpdate(J0, dq, Eigen::Vector2d(nan, 0.0), 0.5), std::invalid_argument);
  EXPECT_THROW(jac::broydenUpdate(mat(nan, 0, 0, 1), dq, dx, 0.5), std::invalid_argument);
  EXPECT_THROW(jac::broydenUpdate(J0, dq, dx, 0.5, -1.0), std::invalid_argument);
}

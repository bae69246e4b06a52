#include "visual_collision_learning/jacobian/damped_inverse.h"

#include <gtest/gtest.h>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace jac = visual_collision_learning::jacobian;

namespace {

Eigen::Matrix2d mat(double a, double b, double c, double d) {
  Eigen::Matrix2d m;
  m << a, b, c, d;
  return m;
}

double spectralNorm(const Eigen::Matrix2d& m) { return Eigen::JacobiSVD<Eigen::Matrix2d>(m).singularValues()[0]; }

}  // namespace

TEST(DampedInverse, HandWorkedDiagonal) {
  // diag(2, 0), lambda = 1: sigma / (sigma^2 + lambda^2) = 2 / 5 and 0.
  const Eigen::Matrix2d inv = jac::dampedInverse(mat(2, 0, 0, 0), 1.0);
  EXPECT_NEAR(inv(0, 0), 0.4, 1e-15);
  EXPECT_EQ(inv(0, 1), 0.0);
  EXPECT_EQ(inv(1, 0), 0.0);
  EXPECT_EQ(inv(1, 1), 0.0);
}

TEST(DampedInverse, EqualsTheInverseOfAWellConditionedJacobianAsLambdaVanishes) {
  const Eigen::Matrix2d J = mat(-312.5, -140.25, 187.75, 96.0);  // px/rad, sigma_min ~ 10
  const Eigen::Matrix2d exact = J.inverse();
  const Eigen::Matrix2d undamped = jac::dampedInverse(J, 0.0);
  EXPECT_LT((undamped - exact).cwiseAbs().maxCoeff(), 1e-12 * exact.cwiseAbs().maxCoeff());
  // The relative error of J#_lambda is ~ (lambda / sigma_min)^2.
  for (const double lambda : {1e-2, 1e-4, 1e-6}) {
    const Eigen::Matrix2d damped = jac::dampedInverse(J, lambda);
    EXPECT_LT((damped - exact).norm() / exact.norm(), 1e-2 * lambda) << "lambda " << lambda;
  }
}

TEST(DampedInverse, StaysBoundedNearASingularity) {
  // Rows almost parallel: sigma_min ~ 4e-10 px/rad. The plain inverse is ~1e9 rad/px; the damped one is bounded by
  // 1 / (2 lambda) whatever J.
  const Eigen::Matrix2d J = mat(100.0, 200.0, 50.0, 100.0 + 1e-9);
  EXPECT_GT(spectralNorm(J.inverse()), 1e8);
  for (const double lambda : {0.1, 1.0, 10.0, 100.0}) {
    const Eigen::Matrix2d inv = jac::dampedInverse(J, lambda);
    EXPECT_LE(spectralNorm(inv), 1.0 / (2.0 * lambda) * (1.0 + 1e-12)) << "lambda " << lambda;
    // Its singular values are sigma / (sigma^2 + lambda^2) of J's.
    const Eigen::Vector2d sigma = Eigen::JacobiSVD<Eigen::Matrix2d>(J).singularValues();
    EXPECT_NEAR(spectralNorm(inv), sigma[0] / (sigma[0] * sigma[0] + lambda * lambda), 1e-12) << "lambda " << lambda;
  }
  // Exactly singular too.
  EXPECT_LE(spectralNorm(jac::dampedInverse(mat(1, 2, 2, 4), 0.5)), 1.0 + 1e-12);
}

TEST(DampedInverse, BoundHoldsForRandomJacobians) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-500.0, 500.0);
  for (int k = 0; k < 200; ++k) {
    Eigen::Matrix2d J = mat(u(rng), u(rng), u(rng), u(rng));
    if (k % 2 == 0) J.row(1) = 0.3 * J.row(0);  // rank 1 every other draw
    const double lambda = 1.0 + k;
    EXPECT_LE(spectralNorm(jac::dampedInverse(J, lambda)), 1.0 / (2.0 * lambda) * (1.0 + 1e-12));
  }
}

TEST(DampedInverse, RefusesBadInput) {
  const Eigen::Matrix2d J = mat(1, 0, 0, 1);
  EXPECT_THROW(jac::dampedInverse(J, -1.0), std::invalid_argument);
  EXPECT_THROW(jac::dampedInverse(J, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(jac::dampedInverse(J, std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_THROW(jac::dampedInverse(mat(1, std::numeric_limits<double>::quiet_NaN(), 0, 1), 1.0), std::invalid_argument);
  EXPECT_THROW(jac::dampedInverse(mat(1, 2, 2, 4), 0.0), std::domain_error);
}

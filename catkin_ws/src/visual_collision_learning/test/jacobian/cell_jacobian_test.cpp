#include "visual_collision_learning/jacobian/cell_jacobian.h"

#include "visual_collision_learning/jacobian/config_error.h"
#include "visual_collision_learning/jacobian/test_displacements.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace jac = visual_collision_learning::jacobian;

namespace {

/// A plausible image Jacobian of the arm's body point [px/rad].
Eigen::Matrix2d knownJ() {
  Eigen::Matrix2d J;
  J << -312.5, -140.25, 187.75, 96.0;
  return J;
}

std::vector<Eigen::Vector2d> imageDisplacements(const Eigen::Matrix2d& J, const std::vector<Eigen::Vector2d>& dq) {
  std::vector<Eigen::Vector2d> dx;
  for (const auto& d : dq) dx.push_back(J * d);
  return dx;
}

void expectAllNaN(const Eigen::Matrix2d& J) {
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(std::isnan(J(k / 2, k % 2))) << "J(" << k / 2 << ", " << k % 2 << ")";
}

}  // namespace

TEST(CellJacobian, RecoversAKnownJacobianFromThePapersFourDisplacements) {
  const auto dq = jac::defaultTestDisplacements();
  const auto r = jac::estimateCellJacobian(dq, imageDisplacements(knownJ(), dq));
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.status, jac::CellJacobianStatus::kOk);
  EXPECT_TRUE(r.reason.empty());
  EXPECT_EQ(r.samples, 4);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(r.J(k / 2, k % 2), knownJ()(k / 2, k % 2), 1e-9);
  EXPECT_NEAR(r.residual_rms_px, 0.0, 1e-9);
  // Q's singular values are sqrt(2) * 10 deg and sqrt(2) * 5 deg.
  EXPECT_NEAR(r.condition_of_Q, 2.0, 1e-12);
}

TEST(CellJacobian, HandWorkedLeastSquares) {
  // Axis displacements +-0.1 on q1, +-0.2 on q2: column 1 of J is (dx1 - dx2) / 0.2, column 2 (dx3 - dx4) / 0.4.
  const auto dq = jac::axisTestDisplacements(0.1, 0.2);
  const std::vector<Eigen::Vector2d> dx{{10.0, 2.0}, {-12.0, -2.0}, {3.0, 40.0}, {-1.0, -44.0}};
  const auto r = jac::estimateCellJacobian(dq, dx);
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_NEAR(r.J(0, 0), 110.0, 1e-12);
  EXPECT_NEAR(r.J(1, 0), 20.0, 1e-12);
  EXPECT_NEAR(r.J(0, 1), 10.0, 1e-12);
  EXPECT_NEAR(r.J(1, 1), 210.0, 1e-12);
  // Residuals (-1, 0), (-1, 0), (1, -2), (1, -2): mean square 12 / 4 = 3.
  EXPECT_NEAR(r.residual_rms_px, std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(r.condition_of_Q, 2.0, 1e-12);
}

TEST(CellJacobian, NoisySamplesStayWithinTheNoiseBound) {
  // Gaussian image noise sigma per coordinate; with the axis design column k of J is a difference of two samples
  // over 2 dq_k, so its error per entry has standard deviation sigma * sqrt(2) / (2 dq_k):
  // 4.05 px/rad on q1 (5 deg), 2.03 px/rad on q2 (10 deg) for sigma = 0.5 px. Bound: 5 standard deviations.
  const double sigma = 0.5;
  const auto dq = jac::defaultTestDisplacements();
  const double sd[2] = {sigma * std::sqrt(2.0) / (2.0 * dq[0][0]), sigma * std::sqrt(2.0) / (2.0 * dq[2][1])};
  std::mt19937 rng(20240611);
  std::normal_distribution<double> noise(0.0, sigma);
  for (int trial = 0; trial < 50; ++trial) {
    auto dx = imageDisplacements(knownJ(), dq);
    for (auto& d : dx) d += Eigen::Vector2d(noise(rng), noise(rng));
    const auto r = jac::estimateCellJacobian(dq, dx);
    ASSERT_TRUE(r.valid) << r.reason;
    for (int row = 0; row < 2; ++row) {
      for (int col = 0; col < 2; ++col) {
        EXPECT_NEAR(r.J(row, col), knownJ()(row, col), 5.0 * sd[col]) << "trial " << trial;
      }
    }
    EXPECT_LT(r.residual_rms_px, 5.0 * sigma);
  }
}

TEST(CellJacobian, ManyNoisySamplesAverageTheNoiseOut) {
  // 400 random displacements within +-5 deg x +-10 deg, sigma = 0.5 px: the error shrinks as 1/sqrt(l), to
  // sigma / (sqrt(l) * rms(dq1)) = 0.5 / (20 * 0.0873 / sqrt(3)) ~ 0.5 px/rad on q1. Bound 5 px/rad (10 sd).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.5);
  std::vector<Eigen::Vector2d> dq, dx;
  for (int k = 0; k < 400; ++k) {
    dq.emplace_back(0.0873 * u(rng), 0.1745 * u(rng));
    dx.push_back(knownJ() * dq.back() + Eigen::Vector2d(noise(rng), noise(rng)));
  }
  const auto r = jac::estimateCellJacobian(dq, dx);
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_LT((r.J - knownJ()).cwiseAbs().maxCoeff(), 5.0);
  EXPECT_NEAR(r.residual_rms_px, 0.5 * std::sqrt(2.0), 0.1);  // |noise| is 2-D: rms sqrt(2) sigma
  EXPECT_EQ(r.samples, 400);
}

TEST(CellJacobian, TwoIndependentSamplesAreExactlyDetermined) {
  const std::vector<Eigen::Vector2d> dq{{0.05, 0.01}, {-0.02, 0.1}};
  const auto r = jac::estimateCellJacobian(dq, imageDisplacements(knownJ(), dq));
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_LT((r.J - knownJ()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(r.residual_rms_px, 0.0, 1e-9);
}

TEST(CellJacobian, AllDisplacementsAlongOneJointAreRankDeficient) {
  const std::vector<Eigen::Vector2d> dq{{0.1, 0.0}, {-0.1, 0.0}, {0.05, 0.0}, {0.2, 0.0}};
  const auto r = jac::estimateCellJacobian(dq, imageDisplacements(knownJ(), dq));
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.status, jac::CellJacobianStatus::kRankDeficient);
  EXPECT_NE(r.reason.find("rank-deficient"), std::string::npos) << r.reason;
  EXPECT_TRUE(std::isinf(r.condition_of_Q));
  EXPECT_EQ(r.samples, 4);
  expectAllNaN(r.J);  // not inverted, not zero-filled
  EXPECT_TRUE(std::isnan(r.residual_rms_px));
}

TEST(CellJacobian, CollinearDiagonalAndZeroDisplacementsAreRankDeficient) {
  const std::vector<Eigen::Vector2d> diagonal{{0.1, 0.2}, {-0.05, -0.1}, {0.3, 0.6}};
  EXPECT_EQ(jac::estimateCellJacobian(diagonal, imageDisplacements(knownJ(), diagonal)).status,
            jac::CellJacobianStatus::kRankDeficient);
  const std::vector<Eigen::Vector2d> zero(3, Eigen::Vector2d::Zero());
  EXPECT_EQ(jac::estimateCellJacobian(zero, zero).status, jac::CellJacobianStatus::kRankDeficient);
}

TEST(CellJacobian, IllConditionedQIsFlaggedAboveTheThreshold) {
  // Singular values 0.1 and 1e-5: cond(Q) = 1e4.
  const std::vector<Eigen::Vector2d> dq{{0.1, 0.0}, {0.0, 1e-5}};
  const auto dx = imageDisplacements(knownJ(), dq);
  const auto r = jac::estimateCellJacobian(dq, dx);  // default max_condition 1e3
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.status, jac::CellJacobianStatus::kIllConditioned);
  EXPECT_NE(r.reason.find("ill-conditioned"), std::string::npos) << r.reason;
  EXPECT_NEAR(r.condition_of_Q, 1e4, 1e-6);
  expectAllNaN(r.J);

  jac::CellJacobianParams loose;
  loose.max_condition = 1e5;
  const auto ok = jac::estimateCellJacobian(dq, dx, loose);
  ASSERT_TRUE(ok.valid) << ok.reason;
  EXPECT_LT((ok.J - knownJ()).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(CellJacobian, FewerThanTwoSamplesAreInvalid) {
  const auto none = jac::estimateCellJacobian({}, {});
  EXPECT_FALSE(none.valid);
  EXPECT_EQ(none.status, jac::CellJacobianStatus::kTooFewSamples);
  EXPECT_EQ(none.samples, 0);
  const auto one = jac::estimateCellJacobian({Eigen::Vector2d(0.1, 0.1)}, {Eigen::Vector2d(3.0, 4.0)});
  EXPECT_FALSE(one.valid);
  EXPECT_EQ(one.status, jac::CellJacobianStatus::kTooFewSamples);
  EXPECT_NE(one.reason.find("too few samples: 1"), std::string::npos) << one.reason;
  expectAllNaN(one.J);
}

TEST(CellJacobian, NonFiniteInputIsInvalidAndSaysWhere) {
  auto dq = jac::defaultTestDisplacements();
  auto dx = imageDisplacements(knownJ(), dq);
  dx[2][1] = std::numeric_limits<double>::quiet_NaN();
  const auto r = jac::estimateCellJacobian(dq, dx);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.status, jac::CellJacobianStatus::kNonFinite);
  EXPECT_NE(r.reason.find("sample 2"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("dx"), std::string::npos) << r.reason;
  expectAllNaN(r.J);

  dx = imageDisplacements(knownJ(), dq);
  dq[0][0] = std::numeric_limits<double>::infinity();
  const auto s = jac::estimateCellJacobian(dq, dx);
  EXPECT_EQ(s.status, jac::CellJacobianStatus::kNonFinite);
  EXPECT_NE(s.reason.find("dq"), std::string::npos) << s.reason;
}

TEST(CellJacobian, MismatchedLengthsThrow) {
  const auto dq = jac::defaultTestDisplacements();
  EXPECT_THROW(jac::estimateCellJacobian(dq, std::vector<Eigen::Vector2d>(3)), std::invalid_argument);
}

TEST(CellJacobian, ParamsOutOfRangeNameTheField) {
  const auto dq = jac::defaultTestDisplacements();
  const auto dx = imageDisplacements(knownJ(), dq);
  jac::CellJacobianParams p;
  p.max_condition = 0.5;
  try {
    jac::estimateCellJacobian(dq, dx, p);
    ADD_FAILURE() << "no error";
  } catch (const jac::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "cell_jacobian.max_condition");
  }
  p = jac::CellJacobianParams();
  p.rank_tolerance = 0.0;
  try {
    jac::estimateCellJacobian(dq, dx, p);
    ADD_FAILURE() << "no error";
  } catch (const jac::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "cell_jacobian.rank_tolerance");
  }
}

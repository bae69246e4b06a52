#include "visual_collision_learning/jacobian/jacobian_grid.h"

#include "visual_collision_learning/jacobian/config_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace jac = visual_collision_learning::jacobian;

namespace {

Eigen::Matrix2d mat(double a, double b, double c, double d) {
  Eigen::Matrix2d m;
  m << a, b, c, d;
  return m;
}

jac::JacobianCell validCell(const Eigen::Matrix2d& J) {
  jac::JacobianCell c;
  c.J = J;
  c.valid = true;
  c.samples = 4;
  c.residual_rms_px = 0.0;
  c.condition = 2.0;
  return c;
}

/// n1 x n2 grid over q1 in [0, n1 - 1], q2 in [0, 2 (n2 - 1)]: node spacing 1 rad x 2 rad.
jac::JacobianGridSpec unitSpec(int n1, int n2) {
  jac::JacobianGridSpec spec;
  spec.n1 = n1;
  spec.n2 = n2;
  spec.q_min = Eigen::Vector2d(0.0, 0.0);
  spec.q_max = Eigen::Vector2d(n1 - 1.0, 2.0 * (n2 - 1));
  return spec;
}

/// 2 x 2 grid with corner Jacobians chosen so that each entry comes from one corner only.
jac::JacobianGrid cornerGrid() {
  jac::JacobianGrid grid(unitSpec(2, 2));
  grid.setCell(0, 0, validCell(mat(0, 0, 0, 0)));
  grid.setCell(1, 0, validCell(mat(4, 0, 0, 0)));
  grid.setCell(0, 1, validCell(mat(0, 8, 0, 0)));
  grid.setCell(1, 1, validCell(mat(0, 0, 16, 0)));
  return grid;
}

void expectMatEq(const Eigen::Matrix2d& actual, const Eigen::Matrix2d& expected, double tolerance) {
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(actual(k / 2, k % 2), expected(k / 2, k % 2), tolerance) << "entry (" << k / 2 << ", " << k % 2 << ")";
  }
}

}  // namespace

TEST(JacobianGrid, StartsWithAllCellsInvalid) {
  const jac::JacobianGrid grid;
  EXPECT_EQ(grid.spec().cellCount(), 121);
  EXPECT_EQ(grid.cells().size(), 121u);
  EXPECT_EQ(grid.validCellCount(), 0);
  EXPECT_FALSE(grid.cell(3, 4).valid);
}

TEST(JacobianGrid, BadSpecThrowsConfigError) {
  jac::JacobianGridSpec spec;
  spec.n2 = 1;
  EXPECT_THROW(jac::JacobianGrid grid(spec), jac::ConfigError);
}

TEST(JacobianGrid, SetAndGetCells) {
  jac::JacobianGrid grid;
  grid.setCell(2, 7, validCell(mat(1, 2, 3, 4)));
  EXPECT_TRUE(grid.cell(2, 7).valid);
  EXPECT_EQ(grid.cell(2, 7).J, mat(1, 2, 3, 4));
  EXPECT_EQ(grid.cells()[static_cast<std::size_t>(grid.spec().index(2, 7))].J, mat(1, 2, 3, 4));
  EXPECT_EQ(grid.validCellCount(), 1);
  EXPECT_THROW(grid.cell(11, 0), std::out_of_range);
  EXPECT_THROW(grid.cell(0, -1), std::out_of_range);
  EXPECT_THROW(grid.setCell(-1, 0, validCell(mat(1, 2, 3, 4))), std::out_of_range);
}

TEST(JacobianGrid, RefusesAValidCellWithNonFiniteJ) {
  jac::JacobianGrid grid;
  EXPECT_THROW(grid.setCell(0, 0, validCell(mat(1, std::numeric_limits<double>::quiet_NaN(), 3, 4))),
               std::invalid_argument);
  jac::JacobianCell negative = validCell(mat(1, 2, 3, 4));
  negative.samples = -1;
  EXPECT_THROW(grid.setCell(0, 0, negative), std::invalid_argument);
  EXPECT_FALSE(grid.cell(0, 0).valid);  // unchanged
  jac::JacobianCell invalid;            // NaN J is fine when invalid
  EXPECT_NO_THROW(grid.setCell(0, 0, invalid));
}

TEST(JacobianGrid, LookupAtEveryNodeReturnsThatCellExactly) {
  jac::JacobianGrid grid;  // the paper's 11 x 11 grid, whose node postures are not exact multiples of the step
  for (int i = 0; i < 11; ++i) {
    for (int j = 0; j < 11; ++j) {
      grid.setCell(i, j, validCell(mat(1.0 / (i + 1), -std::sqrt(j + 2.0), 0.1 * i * j, std::exp(0.1 * (i - j)))));
    }
  }
  for (int i = 0; i < 11; ++i) {
    for (int j = 0; j < 11; ++j) {
      const jac::JacobianLookup r = grid.lookup(grid.spec().nodePosture(i, j));
      ASSERT_TRUE(r.valid);
      EXPECT_TRUE(r.interpolated);
      EXPECT_FALSE(r.clamped);
      EXPECT_FALSE(r.fallback);
      for (int k = 0; k < 4; ++k) {
        EXPECT_EQ(r.J(k / 2, k % 2), grid.cell(i, j).J(k / 2, k % 2)) << "cell (" << i << ", " << j << ")";
      }
    }
  }
}

TEST(JacobianGrid, LookupBetweenNodesIsBilinear) {
  const jac::JacobianGrid grid = cornerGrid();
  // Centre: weights 1/4 each -> (4 / 4, 8 / 4, 16 / 4, 0).
  jac::JacobianLookup r = grid.lookup(Eigen::Vector2d(0.5, 1.0));
  ASSERT_TRUE(r.valid);
  EXPECT_TRUE(r.interpolated);
  EXPECT_FALSE(r.fallback);
  EXPECT_FALSE(r.clamped);
  expectMatEq(r.J, mat(1, 2, 4, 0), 1e-15);
  // t = 0.25 along q1, s = 0.5 along q2: weights 0.375, 0.125, 0.375, 0.125 -> (0.5, 3, 2, 0).
  r = grid.lookup(Eigen::Vector2d(0.25, 1.0));
  expectMatEq(r.J, mat(0.5, 3, 2, 0), 1e-15);
  // On the edge q2 = 0 only the two lower nodes count: t = 0.75 -> 0.75 * 4 from (1, 0).
  r = grid.lookup(Eigen::Vector2d(0.75, 0.0));
  EXPECT_TRUE(r.interpolated);
  expectMatEq(r.J, mat(3, 0, 0, 0), 1e-15);
}

TEST(JacobianGrid, LookupOfAnAffineFieldIsExactInsideALargerGrid) {
  // Bilinear interpolation reproduces a field affine in q: J(q) = A + q1 B + q2 C.
  const Eigen::Matrix2d A = mat(100, -20, 30, 250), B = mat(-5, 2, 1, 0.5), C = mat(0.25, -1, 3, 2);
  jac::JacobianGrid grid(unitSpec(5, 4));
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 4; ++j) {
      const Eigen::Vector2d q = grid.spec().nodePosture(i, j);
      grid.setCell(i, j, validCell(A + q[0] * B + q[1] * C));
    }
  }
  for (const Eigen::Vector2d& q : {Eigen::Vector2d(0.3, 0.7), Eigen::Vector2d(2.5, 3.9), Eigen::Vector2d(3.99, 6.0)}) {
    const auto r = grid.lookup(q);
    EXPECT_TRUE(r.interpolated);
    expectMatEq(r.J, A + q[0] * B + q[1] * C, 1e-12);
  }
}

TEST(JacobianGrid, OutsideTheRangeClampsAndSaysSo) {
  const jac::JacobianGrid grid = cornerGrid();
  // q1 below the range, q2 at the centre: same as q1 = 0 -> nodes (0, 0) and (0, 1), half each.
  jac::JacobianLookup r = grid.lookup(Eigen::Vector2d(-3.0, 1.0));
  ASSERT_TRUE(r.valid);
  EXPECT_TRUE(r.clamped);
  EXPECT_TRUE(r.interpolated);
  expectMatEq(r.J, mat(0, 4, 0, 0), 1e-15);
  // Beyond both upper limits: node (1, 1).
  r = grid.lookup(Eigen::Vector2d(7.0, 9.0));
  EXPECT_TRUE(r.clamped);
  EXPECT_EQ(r.J, mat(0, 0, 16, 0));
  // On the limit itself is inside.
  r = grid.lookup(Eigen::Vector2d(1.0, 2.0));
  EXPECT_FALSE(r.clamped);
  EXPECT_EQ(r.J, mat(0, 0, 16, 0));
}

TEST(JacobianGrid, InvalidCellRenormalisesTheOtherWeights) {
  jac::JacobianGrid grid = cornerGrid();
  grid.setCell(1, 1, jac::JacobianCell());  // invalid
  // Centre: the three valid nodes, 1/4 each, renormalised to 1/3 -> (4/3, 8/3, 0, 0).
  jac::JacobianLookup r = grid.lookup(Eigen::Vector2d(0.5, 1.0));
  ASSERT_TRUE(r.valid);
  EXPECT_TRUE(r.fallback);
  EXPECT_FALSE(r.interpolated);
  expectMatEq(r.J, mat(4.0 / 3.0, 8.0 / 3.0, 0, 0), 1e-14);
  // Along the lower edge the invalid node has weight 0: a plain interpolation.
  r = grid.lookup(Eigen::Vector2d(0.5, 0.0));
  EXPECT_FALSE(r.fallback);
  EXPECT_TRUE(r.interpolated);
  expectMatEq(r.J, mat(2, 0, 0, 0), 1e-15);
}

TEST(JacobianGrid, NoValidSurroundingNodeFallsBackToTheNearestValidCell) {
  jac::JacobianGrid grid(unitSpec(4, 4));          // spacing 1 rad x 2 rad
  grid.setCell(2, 0, validCell(mat(1, 1, 1, 1)));  // node (2, 0)
  grid.setCell(3, 3, validCell(mat(9, 9, 9, 9)));  // node (3, 6)
  // q = (0.5, 1) in the cell of nodes (0..1, 0..1), all invalid: (2, 0) is at distance^2 1.5^2 + 1^2 = 3.25,
  // (3, 6) at 2.5^2 + 5^2 = 31.25.
  jac::JacobianLookup r = grid.lookup(Eigen::Vector2d(0.5, 1.0));
  ASSERT_TRUE(r.valid);
  EXPECT_TRUE(r.fallback);
  EXPECT_FALSE(r.interpolated);
  EXPECT_EQ(r.J, mat(1, 1, 1, 1));
  // Exactly on an invalid node (the only weight is on it): the nearest valid cell as well.
  r = grid.lookup(grid.spec().nodePosture(3, 2));
  EXPECT_TRUE(r.fallback);
  EXPECT_EQ(r.J, mat(9, 9, 9, 9));
}

TEST(JacobianGrid, AnEmptyGridGivesAnInvalidLookup) {
  const jac::JacobianGrid grid;
  const jac::JacobianLookup r = grid.lookup(grid.spec().nodePosture(5, 5));
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(r.fallback);
  EXPECT_TRUE(std::isnan(r.J(0, 0)));
}

TEST(JacobianGrid, NonFinitePostureThrows) {
  const jac::JacobianGrid grid = cornerGrid();
  EXPECT_THROW(grid.lookup(Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 0.0)), std::invalid_argument);
  EXPECT_THROW(grid.nearestNode(Eigen::Vector2d(0.0, std::numeric_limits<double>::infinity())), std::invalid_argument);
}

TEST(JacobianGrid, NearestNodeRoundsAndClamps) {
  const jac::JacobianGrid grid(unitSpec(4, 4));  // spacing 1 x 2
  EXPECT_EQ(grid.nearestNode(Eigen::Vector2d(1.4, 2.9)), Eigen::Vector2i(1, 1));
  EXPECT_EQ(grid.nearestNode(Eigen::Vector2d(1.6, 3.1)), Eigen::Vector2i(2, 2));
  EXPECT_EQ(grid.nearestNode(Eigen::Vector2d(-5.0, 100.0)), Eigen::Vector2i(0, 3));
}

#include "visual_collision_learning/evaluation/cell_error_accumulator.h"

#include "grid_fixture.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ev = visual_collision_learning::evaluation;

namespace {

ev::TrueJacobianSample sample(double q1, double q2, double dq1, double dq2, double j11, double j22) {
  Eigen::Matrix2d J;
  J << j11, 0.0, 0.0, j22;
  return {Eigen::Vector2d(q1, q2), Eigen::Vector2d(dq1, dq2), J};
}

Eigen::Matrix2d diag(double a, double b) {
  Eigen::Matrix2d m;
  m << a, 0.0, 0.0, b;
  return m;
}

}  // namespace

TEST(CellErrorAccumulator, ReferenceIsTheFitToEachProbesOwnPoint) {
  auto grid = ev::test::twoByTwoGrid();
  ev::test::setValid(grid, 0, 0, diag(11, 10));
  ev::test::setValid(grid, 1, 0, diag(10, 20));
  ev::test::setValid(grid, 1, 1, diag(5, 5));  // valid, but only one probe there: no reference
  ev::CellErrorAccumulator acc;
  // Node (0, 0): two tests of the same point, J_true = 10 I: reference 10 I; |diag(1, 0)|_F / |10 I|_F = 1 / sqrt(200).
  acc.addTrueSample(1, sample(0, 0, 0.1, 0, 10, 10));
  acc.addTrueSample(2, sample(0, 0, 0, 0.1, 10, 10));
  // Node (1, 0): a different body point per test, J_true diag(10, 10) along q1, diag(20, 20) along q2:
  // sum J dq dq^T = diag(0.1, 0.2), sum dq dq^T = diag(0.01, 0.01), so the reference is diag(10, 20): error 0.
  acc.addTrueSample(3, sample(1, 0, 0.1, 0, 10, 10));
  acc.addTrueSample(4, sample(1 + 5e-4, 0, 0, 0.1, 20, 20));  // within the 1e-3 rad node tolerance
  acc.addTrueSample(5, sample(1 + 2e-3, 0, 0.1, 0.1, 99, 99));  // too far from the node
  acc.addTrueSample(6, sample(1, 0, 0.1, 0.1, 99, 99));         // at the node, but not a learning probe
  acc.addTrueSample(7, sample(1, 1, 0.1, 0, 5, 5));
  for (std::uint32_t id : {1u, 2u, 3u, 4u, 5u, 7u}) acc.addProbe(id);

  const ev::CellErrors e = acc.evaluate(grid);
  EXPECT_EQ(e.cells, 4);
  EXPECT_EQ(e.valid_cells, 3);
  ASSERT_EQ(e.errors.size(), 2u);
  EXPECT_NEAR(e.errors[0], 1.0 / std::sqrt(200.0), 1e-12);
  EXPECT_NEAR(e.errors[1], 0.0, 1e-12);
  EXPECT_EQ(e.summary.count, 2);
  EXPECT_NEAR(e.summary.median, 1.0 / std::sqrt(200.0), 1e-12);  // the upper of the two
  EXPECT_NEAR(e.summary.p90, 1.0 / std::sqrt(200.0), 1e-12);
  ASSERT_EQ(e.by_cell.size(), 2u);
  EXPECT_NEAR(e.by_cell[0][0], 1.0 / std::sqrt(200.0), 1e-12);
  EXPECT_TRUE(std::isnan(e.by_cell[0][1]));  // invalid
  EXPECT_NEAR(e.by_cell[1][0], 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(e.by_cell[1][1]));  // no reference
}

TEST(CellErrorAccumulator, ParallelTestsGiveNoReference) {
  auto grid = ev::test::twoByTwoGrid();
  ev::test::setValid(grid, 0, 0, diag(10, 10));
  ev::CellErrorAccumulator acc;
  acc.addTrueSample(1, sample(0, 0, 0.1, 0, 10, 10));
  acc.addTrueSample(2, sample(0, 0, -0.1, 0, 10, 10));  // sum dq dq^T is singular
  acc.addProbe(1);
  acc.addProbe(2);
  const ev::CellErrors e = acc.evaluate(grid);
  EXPECT_EQ(e.valid_cells, 1);
  EXPECT_TRUE(e.errors.empty());
  EXPECT_TRUE(std::isnan(e.summary.median));
}

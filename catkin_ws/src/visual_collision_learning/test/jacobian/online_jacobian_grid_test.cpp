#include "visual_collision_learning/jacobian/online_jacobian_grid.h"

#include "visual_collision_learning/jacobian/config_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace jac = visual_collision_learning::jacobian;

namespace {

/// 3 x 3 grid, spacing 1 rad x 1 rad, every cell valid with J = 10 I.
jac::JacobianGrid uniformGrid() {
  jac::JacobianGridSpec spec;
  spec.n1 = 3;
  spec.n2 = 3;
  spec.q_min = Eigen::Vector2d(0.0, 0.0);
  spec.q_max = Eigen::Vector2d(2.0, 2.0);
  jac::JacobianGrid grid(spec);
  jac::JacobianCell c;
  c.J = 10.0 * Eigen::Matrix2d::Identity();
  c.valid = true;
  c.samples = 4;
  c.residual_rms_px = 0.0;
  c.condition = 2.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) grid.setCell(i, j, c);
  }
  return grid;
}

jac::OnlineJacobianParams params(double alpha, jac::OnlineUpdateMode mode) {
  jac::OnlineJacobianParams p;
  p.alpha = alpha;
  p.mode = mode;
  return p;
}

int changedCells(const jac::JacobianGrid& a, const jac::JacobianGrid& b) {
  int n = 0;
  for (std::size_t k = 0; k < a.cells().size(); ++k) n += a.cells()[k].J != b.cells()[k].J ? 1 : 0;
  return n;
}

}  // namespace

TEST(OnlineJacobianGrid, NearestModeUpdatesOneCellToTheSecant) {
  const jac::JacobianGrid before = uniformGrid();
  jac::OnlineJacobianGrid online(before, params(1.0, jac::OnlineUpdateMode::kNearest));
  const Eigen::Vector2d q(1.2, 0.9), dq(0.05, -0.02), dx(1.0, 0.4);
  const jac::OnlineUpdateResult r = online.update(q, dq, dx);
  EXPECT_EQ(r.cells_updated, 1);
  EXPECT_FALSE(r.clamped);
  EXPECT_NEAR(r.prediction_error_px, (dx - 10.0 * dq).norm(), 1e-12);
  EXPECT_EQ(changedCells(before, online.grid()), 1);
  const jac::JacobianCell& c = online.grid().cell(1, 1);
  EXPECT_LT((c.J * dq - dx).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(c.online_updates, 1);
  EXPECT_EQ(c.samples, 4);  // the estimate's bookkeeping stays
  // The node's lookup now predicts the move exactly.
  EXPECT_LT((online.lookup(online.grid().spec().nodePosture(1, 1)).J * dq - dx).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(OnlineJacobianGrid, BilinearModeSplitsAlphaOverTheFourNodes) {
  const jac::JacobianGrid before = uniformGrid();
  jac::OnlineJacobianGrid online(before, params(1.0, jac::OnlineUpdateMode::kBilinear));
  const Eigen::Vector2d q(0.5, 1.5), dq(0.1, 0.0), dx(2.0, 1.0);
  const jac::OnlineUpdateResult r = online.update(q, dq, dx);
  EXPECT_EQ(r.cells_updated, 4);
  // Each of nodes (0..1, 1..2) gets alpha 1/4: J + 0.25 (dx - J dq) dq^T / |dq|^2, i.e. column 1 moves a quarter of
  // the way from (10, 0) to dx / 0.1 = (20, 10).
  for (const auto& ij : {Eigen::Vector2i(0, 1), Eigen::Vector2i(1, 1), Eigen::Vector2i(0, 2), Eigen::Vector2i(1, 2)}) {
    const Eigen::Matrix2d& J = online.grid().cell(ij[0], ij[1]).J;
    EXPECT_NEAR(J(0, 0), 12.5, 1e-12);
    EXPECT_NEAR(J(1, 0), 2.5, 1e-12);
    EXPECT_EQ(J(0, 1), 0.0);
    EXPECT_EQ(J(1, 1), 10.0);
  }
  EXPECT_EQ(changedCells(before, online.grid()), 4);
}

TEST(OnlineJacobianGrid, BilinearModeAtANodeUpdatesThatNodeOnly) {
  jac::JacobianGrid grid = uniformGrid();
  jac::JacobianGridSpec spec = grid.spec();
  // Node (1, 1) of this grid sits at (0.9999999999999999, 1.0000000000000002) in node units: without snapping,
  // rounding would give its neighbours weights of ~1e-16 and count an update for each of them.
  spec.q_min = Eigen::Vector2d(0.3, 0.1);
  spec.q_max = Eigen::Vector2d(1.0, 0.7);
  jac::JacobianGrid odd(spec);
  for (int k = 0; k < 9; ++k) odd.setCell(k / 3, k % 3, grid.cells()[static_cast<std::size_t>(k)]);
  jac::OnlineJacobianGrid online(odd, params(1.0, jac::OnlineUpdateMode::kBilinear));
  const jac::OnlineUpdateResult r =
      online.update(spec.nodePosture(1, 1), Eigen::Vector2d(0.01, 0.02), Eigen::Vector2d(1.0, 1.0));
  EXPECT_EQ(r.cells_updated, 1);
  EXPECT_EQ(online.grid().cell(1, 1).online_updates, 1);
}

TEST(OnlineJacobianGrid, InvalidCellsAreNotUpdated) {
  jac::JacobianGrid grid = uniformGrid();
  grid.setCell(1, 1, jac::JacobianCell());
  jac::OnlineJacobianGrid online(grid, params(1.0, jac::OnlineUpdateMode::kNearest));
  const jac::OnlineUpdateResult r =
      online.update(Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(0.1, 0.1), Eigen::Vector2d(5.0, 5.0));
  EXPECT_EQ(r.cells_updated, 0);
  EXPECT_FALSE(online.grid().cell(1, 1).valid);
  EXPECT_EQ(online.grid().cell(1, 1).online_updates, 0);
}

TEST(OnlineJacobianGrid, TinyStepsAndZeroAlphaChangeNothing) {
  const jac::JacobianGrid before = uniformGrid();
  jac::OnlineJacobianGrid online(before, params(1.0, jac::OnlineUpdateMode::kBilinear));
  EXPECT_EQ(online.update(Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(1e-9, 0.0), Eigen::Vector2d(5, 5)).cells_updated,
            0);
  jac::OnlineJacobianGrid frozen(before, params(0.0, jac::OnlineUpdateMode::kNearest));
  EXPECT_EQ(frozen.update(Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(0.1, 0.0), Eigen::Vector2d(5, 5)).cells_updated,
            0);
  EXPECT_EQ(changedCells(before, online.grid()), 0);
  EXPECT_EQ(changedCells(before, frozen.grid()), 0);
}

TEST(OnlineJacobianGrid, PostureOutsideTheGridUpdatesTheBoundaryAndSaysSo) {
  jac::OnlineJacobianGrid online(uniformGrid(), params(1.0, jac::OnlineUpdateMode::kNearest));
  const jac::OnlineUpdateResult r =
      online.update(Eigen::Vector2d(5.0, -1.0), Eigen::Vector2d(0.1, 0.0), Eigen::Vector2d(3.0, 0.0));
  EXPECT_TRUE(r.clamped);
  EXPECT_EQ(r.cells_updated, 1);
  EXPECT_EQ(online.grid().cell(2, 0).online_updates, 1);
  EXPECT_NEAR(online.grid().cell(2, 0).J(0, 0), 30.0, 1e-12);
}

TEST(OnlineJacobianGrid, RefusesBadInputAndParams) {
  jac::OnlineJacobianGrid online(uniformGrid());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(online.update(Eigen::Vector2d(nan, 0), Eigen::Vector2d(0.1, 0), Eigen::Vector2d(1, 1)),
               std::invalid_argument);
  EXPECT_THROW(online.update(Eigen::Vector2d(0, 0), Eigen::Vector2d(0.1, 0), Eigen::Vector2d(nan, 1)),
               std::invalid_argument);
  try {
    jac::OnlineJacobianGrid bad(uniformGrid(), params(2.0, jac::OnlineUpdateMode::kNearest));
    ADD_FAILURE() << "no error";
  } catch (const jac::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "online_jacobian.alpha");
  }
  jac::OnlineJacobianParams p;
  p.min_step_rad = -1.0;
  EXPECT_THROW(jac::OnlineJacobianGrid(uniformGrid(), p), jac::ConfigError);
}

// The Jacobian sweep as a tour: the same tests from the same postures as the paper's node-by-node sweep, in
// fewer commands, whatever the grid and test sizes.
#include "visual_collision_learning/experiment/jacobian_sweep.h"
#include "visual_collision_learning/jacobian/test_displacements.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace ex = visual_collision_learning::experiment;
namespace jac = visual_collision_learning::jacobian;

namespace {

using Test = std::array<long, 4>;  // start posture and displacement, in micro-radians

Test key(const Eigen::Vector2d& q, const Eigen::Vector2d& dq) {
  return {std::lround(q[0] * 1e6), std::lround(q[1] * 1e6), std::lround(dq[0] * 1e6), std::lround(dq[1] * 1e6)};
}

/// Drives the moves on an ideal arm that starts at `q0`; returns the tests as (posture before, displacement).
std::vector<Test> drive(const std::vector<ex::SweepMove>& moves, const jac::JacobianGridSpec& grid,
                        Eigen::Vector2d q = Eigen::Vector2d(-1, -1)) {
  std::vector<Test> tests;
  for (const ex::SweepMove& m : moves) {
    const Eigen::Vector2d to = m.mode == ex::ArmPort::Mode::kAbsolute ? m.q : Eigen::Vector2d(q + m.q);
    EXPECT_TRUE(grid.contains(to)) << "a move leaves the grid's range: " << to.transpose();
    if (m.test) {
      EXPECT_TRUE(q.isApprox(grid.nodePosture(m.i, m.j), 1e-12)) << "a test does not start at its node";
      tests.push_back(key(q, to - q));
    }
    q = to;
  }
  std::sort(tests.begin(), tests.end());
  return tests;
}

std::vector<Test> expected(const jac::JacobianGridSpec& grid, const Eigen::Vector2d& dq) {
  std::vector<Test> tests;
  for (int i = 0; i < grid.n1; ++i) {
    for (int j = 0; j < grid.n2; ++j) {
      for (const Eigen::Vector2d& d : jac::nodeTestDisplacements(grid, i, j, dq[0], dq[1])) {
        tests.push_back(key(grid.nodePosture(i, j), d));
      }
    }
  }
  std::sort(tests.begin(), tests.end());
  return tests;
}

}  // namespace

TEST(JacobianSweep, ThePapersGridTakes529CommandsForIts484TestsInsteadOf968) {
  const jac::JacobianGridSpec grid;  // 11 x 11 over the paper's range: nodes 5 and 10 deg apart
  const Eigen::Vector2d dq(jac::degToRad(5), jac::degToRad(10));
  const std::vector<ex::SweepMove> tour = ex::makeJacobianSweep(grid, dq);
  const std::vector<ex::SweepMove> plain = ex::makeJacobianSweep(grid, dq, false);
  EXPECT_EQ(plain.size(), 968u);
  EXPECT_EQ(tour.size(), 529u);
  EXPECT_EQ(drive(tour, grid), expected(grid, dq));
  EXPECT_EQ(drive(plain, grid), expected(grid, dq));
  EXPECT_EQ(std::count_if(tour.begin(), tour.end(), [](const ex::SweepMove& m) { return m.test; }), 484);
  // The 440 tests that end on a node are absolute moves onto it; the 44 half-size ones at the limits go out and back.
  EXPECT_EQ(std::count_if(tour.begin(), tour.end(), [](const ex::SweepMove& m) {
              return m.test && m.mode == ex::ArmPort::Mode::kAbsolute;
            }), 440);
}

TEST(JacobianSweep, EveryTestOnceFromItsNodeForOtherGridsAndTestSizes) {
  const std::vector<std::array<int, 2>> sizes{{2, 2}, {2, 5}, {3, 3}, {4, 7}, {6, 6}, {11, 11}};
  for (const auto& n : sizes) {
    jac::JacobianGridSpec grid;
    grid.n1 = n[0];
    grid.n2 = n[1];
    const Eigen::Vector2d step = grid.step();
    // As large as the spacing, half, twice (tests two nodes on: unbalanced at the edges), mixed, and unrelated.
    const std::vector<Eigen::Vector2d> dqs{step, step / 2, 2 * step, Eigen::Vector2d(step[0], 0.37 * step[1]),
                                           Eigen::Vector2d(0.031, 0.047)};
    for (const Eigen::Vector2d& dq : dqs) {
      if (dq.maxCoeff() >= 0.5) continue;
      SCOPED_TRACE(testing::Message() << n[0] << " x " << n[1] << " nodes, dq " << dq.transpose());
      const std::vector<ex::SweepMove> tour = ex::makeJacobianSweep(grid, dq);
      EXPECT_EQ(drive(tour, grid), expected(grid, dq));
      EXPECT_LE(tour.size(), ex::makeJacobianSweep(grid, dq, false).size());
    }
  }
}

TEST(JacobianSweep, IsDeterministic) {
  const jac::JacobianGridSpec grid;
  const Eigen::Vector2d dq(jac::degToRad(5), jac::degToRad(10));
  const auto a = ex::makeJacobianSweep(grid, dq), b = ex::makeJacobianSweep(grid, dq);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].q, b[k].q);
}

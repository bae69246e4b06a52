#pragma once

#include "visual_collision_learning/experiment/ports.h"
#include "visual_collision_learning/jacobian/jacobian_grid_spec.h"

#include <Eigen/Core>

#include <vector>

namespace visual_collision_learning {
namespace experiment {

/// One command of the Jacobian sweep.
struct SweepMove {
  Eigen::Vector2d q = Eigen::Vector2d::Zero();  ///< a posture (kAbsolute) or a displacement (kRelative) [rad]
  ArmPort::Mode mode = ArmPort::Mode::kAbsolute;
  bool test = false;  ///< one of a node's tests (a probe of "jacobian_learning"); else a move between tests
  int i = 0, j = 0;   ///< the node it starts from (tests) or goes to (moves)
};

/// The commands that run the tests of every node of `grid` (jacobian::nodeTestDisplacements with `dq`).
///
/// chained = false: the paper's procedure as written, a move to the node before each of its tests (two commands
/// per test). chained = true (the default): the same tests, with the same start postures and displacements, in
/// fewer commands. A test that ends on another node (with the paper's settings every full-size test does: the
/// tests are as large as the node spacing) is an edge of a tour of the grid, an Euler circuit of those edges
/// (Hierholzer), so the test that brings the arm to a node is also the move before that node's next test. Edges
/// are driven as absolute moves to the node, so that no error builds up along the tour on a real arm. A test that
/// ends between nodes (the half-size tests inward at a limit, or every test when dq is not the spacing) is an
/// excursion made on the first visit of its node: out, then back to the node. The default grid: 529 commands for
/// its 484 tests instead of 968. Deterministic.
/// @throws std::invalid_argument as jacobian::nodeTestDisplacements.
std::vector<SweepMove> makeJacobianSweep(const jacobian::JacobianGridSpec& grid, const Eigen::Vector2d& dq,
                                         bool chained = true);

}  // namespace experiment
}  // namespace visual_collision_learning

#pragma once

#include "visual_collision_learning/jacobian/jacobian_cell.h"
#include "visual_collision_learning/jacobian/jacobian_grid_spec.h"

#include <Eigen/Core>

#include <limits>
#include <vector>

namespace visual_collision_learning {
namespace jacobian {

/// The Jacobian at a posture, from JacobianGrid::lookup().
struct JacobianLookup {
  /// dx [px] = J dq [rad], px/rad. NaN when !valid.
  Eigen::Matrix2d J = Eigen::Matrix2d::Constant(std::numeric_limits<double>::quiet_NaN());
  bool valid = false;         ///< false only when no cell of the grid is valid
  bool interpolated = false;  ///< plain bilinear interpolation: every surrounding node with weight > 0 is valid
  bool clamped = false;       ///< q was outside [q_min, q_max] and was clamped onto the grid's boundary
  bool fallback = false;      ///< a surrounding node with weight > 0 was invalid (see JacobianGrid::lookup)
};

/// The learnt image Jacobians of an n1 x n2 joint-space grid (paper §3.2) and their interpolation.
class JacobianGrid {
 public:
  /// All cells invalid. @throws ConfigError when the spec is out of range.
  explicit JacobianGrid(const JacobianGridSpec& spec = JacobianGridSpec());

  const JacobianGridSpec& spec() const { return spec_; }
  /// @throws std::out_of_range when (i, j) is outside the grid.
  const JacobianCell& cell(int i, int j) const;
  /// All cells, row-major (JacobianGridSpec::index).
  const std::vector<JacobianCell>& cells() const { return cells_; }
  /// @throws std::out_of_range when (i, j) is outside the grid; std::invalid_argument when the cell is valid with
  /// a non-finite J, or has negative samples / online_updates (the grid is left unchanged).
  void setCell(int i, int j, const JacobianCell& cell);
  int validCellCount() const;

  /// The node (i, j) nearest to q after clamping q onto the grid (ties round half away from zero).
  /// @throws std::invalid_argument when q is not finite.
  Eigen::Vector2i nearestNode(const Eigen::Vector2d& q) const;

  /// The Jacobian at posture q [rad].
  ///
  /// q is first clamped onto [q_min, q_max] (clamped = true if that moved it). With (u, v) its position in node
  /// units and (t, s) = (u - i0, v - j0) in [0, 1] inside the cell of nodes i0..i0+1, j0..j0+1,
  /// \f[ {\bf J}({\bf q}) = (1-t)(1-s) {\bf J}_{i_0 j_0} + t(1-s) {\bf J}_{i_0+1, j_0} + (1-t)s {\bf J}_{i_0, j_0+1}
  ///     + ts {\bf J}_{i_0+1, j_0+1} \f]
  /// Positions within 1e-9 node units of a node snap onto it, and nodes of weight 0 are skipped, so at a node the
  /// result is that cell's J exactly (interpolated = true if the cell is valid).
  /// If a node of weight > 0 is invalid, fallback = true and J is the same sum over the valid ones of the four,
  /// divided by their total weight; if none of them with weight > 0 is valid, J is the J of the valid cell whose
  /// node is nearest to the clamped q in joint space [rad] (the lowest index on ties). valid = false (J NaN) only
  /// when the grid has no valid cell. @throws std::invalid_argument when q is not finite.
  JacobianLookup lookup(const Eigen::Vector2d& q) const;

 private:
  JacobianGridSpec spec_;
  std::vector<JacobianCell> cells_;
};

}  // namespace jacobian
}  // namespace visual_collision_learning

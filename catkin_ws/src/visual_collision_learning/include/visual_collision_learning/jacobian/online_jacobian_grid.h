#pragma once

#include "visual_collision_learning/jacobian/broyden_update.h"
#include "visual_collision_learning/jacobian/jacobian_grid.h"

#include <Eigen/Core>

#include <limits>

namespace visual_collision_learning {
namespace jacobian {

/// Which cells an online update touches.
enum class OnlineUpdateMode {
  kNearest,   ///< the cell whose node is nearest to q, with the full alpha
  kBilinear,  ///< the (up to) four surrounding nodes, each with alpha * its bilinear weight at q
};

struct OnlineJacobianParams {
  double alpha = 0.5;  ///< Broyden learning rate, in [0, 1]
  OnlineUpdateMode mode = OnlineUpdateMode::kNearest;
  double min_step_rad = kBroydenMinStepRad;  ///< shorter steps are ignored [rad], >= 0

  /// Throws ConfigError naming the first field out of range ("online_jacobian.<field>").
  void validate() const;
};

/// What one OnlineJacobianGrid::update() did.
struct OnlineUpdateResult {
  int cells_updated = 0;  ///< 0 when the step was too short, q fell on invalid cells only, or alpha = 0
  /// |dx - J(q) dq| [px] with the J that lookup(q) gave before the update; NaN when the grid had no valid cell.
  double prediction_error_px = std::numeric_limits<double>::quiet_NaN();
  bool clamped = false;  ///< q was outside the grid (the update went to the boundary cells)
};

/// A JacobianGrid refined online with Broyden updates as the arm moves: each observed (q, dq, dx) updates the
/// cell(s) around q. Invalid cells are never updated (nothing to start a secant update from).
class OnlineJacobianGrid {
 public:
  /// @throws ConfigError when params are out of range.
  explicit OnlineJacobianGrid(JacobianGrid grid, const OnlineJacobianParams& params = OnlineJacobianParams());

  /// Applies broydenUpdate to the cell(s) around q (see OnlineUpdateMode), incrementing their online_updates.
  /// @param q posture the move started from [rad] (the cells' J were estimated from moves starting at the node)
  /// @param dq joint displacement of the move [rad]
  /// @param dx observed image displacement [px]
  /// @throws std::invalid_argument when an input is not finite (the grid is left unchanged).
  OnlineUpdateResult update(const Eigen::Vector2d& q, const Eigen::Vector2d& dq, const Eigen::Vector2d& dx);

  const JacobianGrid& grid() const { return grid_; }
  const OnlineJacobianParams& params() const { return params_; }
  JacobianLookup lookup(const Eigen::Vector2d& q) const { return grid_.lookup(q); }

 private:
  JacobianGrid grid_;
  OnlineJacobianParams params_;
};

}  // namespace jacobian
}  // namespace visual_collision_learning

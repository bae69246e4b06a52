#pragma once

#include <memory>

#include "visual_collision_learning/collision/state_transition_model.h"
#include "visual_collision_learning/jacobian/jacobian_grid.h"

namespace visual_collision_learning {
namespace collision {

/// The free-motion model learnt in §3.2, paper Eq. 5:
/// \f[ \hat{\bf x}(t+\Delta t) = {\bf x}(t) + {\bf J}({\bf q}(t)) \Delta{\bf q}(t) \f]
/// with J (px/rad) from JacobianGrid::lookup(q) (bilinear between the grid's cells, clamped onto the grid).
class JacobianTransitionModel : public StateTransitionModel {
 public:
  /// @throws std::invalid_argument when grid is null. A grid without any valid cell is accepted (it may be the
  /// latched one before learning); predict() then throws PredictionUnavailable.
  explicit JacobianTransitionModel(std::shared_ptr<const jacobian::JacobianGrid> grid);

  /// "jacobian".
  std::string name() const override;

  /// x + J(q) dq [px].
  /// @throws std::invalid_argument when the transition is not finite;
  ///         PredictionUnavailable when the grid has no valid cell (never a silent NaN).
  Eigen::Vector2d predict(const Transition& transition) const override;

  /// The image motion J(q) dq [px] that the command should cause.
  /// @throws the same as predict().
  Eigen::Vector2d predictedMotion(const Eigen::Vector2d& q, const Eigen::Vector2d& dq) const;

  /// The grid predictions come from.
  const jacobian::JacobianGrid& grid() const { return *grid_; }

 private:
  std::shared_ptr<const jacobian::JacobianGrid> grid_;
};

}  // namespace collision
}  // namespace visual_collision_learning

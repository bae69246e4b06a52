#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>

#include "visual_collision_learning/collision/transition.h"

namespace visual_collision_learning {
namespace collision {

/// A model cannot predict at all (e.g. its Jacobian grid has no valid cell). ModelSwitcher catches it and counts
/// the model out of that transition rather than comparing a NaN.
class PredictionUnavailable : public std::runtime_error {
 public:
  explicit PredictionUnavailable(const std::string& why) : std::runtime_error(why) {}
};

/// One forward model of the MOSAIC scheme (Wolpert & Kawato 1998; Doya et al. 2002): it predicts where the body
/// will be after a command, \f$ \hat{\bf x}(t+\Delta t) = f({\bf x}(t), {\bf q}(t), \Delta{\bf q}(t)) \f$, and a
/// ModelSwitcher gives the responsibility for a transition to the model that predicted it best.
/// Implementations are immutable once built, so predict() is const and thread-safe.
class StateTransitionModel {
 public:
  /// Models are owned through this interface.
  virtual ~StateTransitionModel() = default;

  /// A short, stable name ("jacobian", "static"), used in messages and reports.
  virtual std::string name() const = 0;

  /// The predicted body position after the transition [px].
  /// @throws std::invalid_argument when the transition is not finite;
  ///         PredictionUnavailable when the model has nothing to predict with.
  virtual Eigen::Vector2d predict(const Transition& transition) const = 0;
};

}  // namespace collision
}  // namespace visual_collision_learning

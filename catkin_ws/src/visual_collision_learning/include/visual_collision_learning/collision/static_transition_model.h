#pragma once

#include "visual_collision_learning/collision/state_transition_model.h"

namespace visual_collision_learning {
namespace collision {

/// The blocked-arm model, paper Eq. 6: the body stays where it was whatever the command,
/// \f[ \hat{\bf x}(t+\Delta t) = {\bf x}(t) \f]
/// It is the model the switcher creates when the Jacobian model fails on a transition (a contact).
class StaticTransitionModel : public StateTransitionModel {
 public:
  /// "static".
  std::string name() const override;

  /// x [px]. @throws std::invalid_argument when the transition is not finite.
  Eigen::Vector2d predict(const Transition& transition) const override;
};

}  // namespace collision
}  // namespace visual_collision_learning

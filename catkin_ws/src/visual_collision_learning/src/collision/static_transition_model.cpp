#include "visual_collision_learning/collision/static_transition_model.h"

#include <stdexcept>

namespace visual_collision_learning {
namespace collision {

std::string StaticTransitionModel::name() const { return "static"; }

Eigen::Vector2d StaticTransitionModel::predict(const Transition& transition) const {
  if (!transition.isFinite()) throw std::invalid_argument("StaticTransitionModel::predict: a non-finite transition");
  return transition.x;
}

}  // namespace collision
}  // namespace visual_collision_learning

#include "visual_collision_learning/collision/jacobian_transition_model.h"

#include <stdexcept>

namespace visual_collision_learning {
namespace collision {

JacobianTransitionModel::JacobianTransitionModel(std::shared_ptr<const jacobian::JacobianGrid> grid)
    : grid_(std::move(grid)) {
  if (!grid_) throw std::invalid_argument("JacobianTransitionModel: the Jacobian grid is null");
}

std::string JacobianTransitionModel::name() const { return "jacobian"; }

Eigen::Vector2d JacobianTransitionModel::predict(const Transition& transition) const {
  if (!transition.isFinite()) throw std::invalid_argument("JacobianTransitionModel::predict: a non-finite transition");
  return transition.x + predictedMotion(transition.q, transition.dq);
}

Eigen::Vector2d JacobianTransitionModel::predictedMotion(const Eigen::Vector2d& q, const Eigen::Vector2d& dq) const {
  if (!q.allFinite() || !dq.allFinite()) {
    throw std::invalid_argument("JacobianTransitionModel::predictedMotion: q or dq is not finite");
  }
  const jacobian::JacobianLookup lookup = grid_->lookup(q);
  if (!lookup.valid) {
    throw PredictionUnavailable("jacobian: the Jacobian grid has no valid cell (not learnt yet)");
  }
  return lookup.J * dq;
}

}  // namespace collision
}  // namespace visual_collision_learning

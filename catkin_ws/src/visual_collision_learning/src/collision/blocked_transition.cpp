#include "visual_collision_learning/collision/blocked_transition.h"

#include <stdexcept>

#include "visual_collision_learning/collision/config_error.h"

namespace visual_collision_learning {
namespace collision {

void BlockedTransitionConfig::validate() const {
  if (!(min_expected_motion_px > 0.0 && min_expected_motion_px <= 1e4)) {
    throw ConfigError("collision.blocked.min_expected_motion_px", mustBe("in (0, 1e4]", min_expected_motion_px));
  }
  if (!(max_still_fraction >= 0.0 && max_still_fraction < 1.0)) {
    throw ConfigError("collision.blocked.max_still_fraction", mustBe("in [0, 1)", max_still_fraction));
  }
  if (!(still_px >= 0.0 && still_px <= 1e4))
    throw ConfigError("collision.blocked.still_px", mustBe("in [0, 1e4]", still_px));
}

bool isBlockedTransition(const Eigen::Vector2d& predicted_motion_px, const Eigen::Vector2d& observed_motion_px,
                         const BlockedTransitionConfig& config) {
  config.validate();
  if (!predicted_motion_px.allFinite() || !observed_motion_px.allFinite()) {
    throw std::invalid_argument("isBlockedTransition: a motion is not finite");
  }
  const double expected = predicted_motion_px.norm();
  if (expected < config.min_expected_motion_px) return false;
  const double observed = observed_motion_px.norm();
  return observed <= config.max_still_fraction * expected || observed < config.still_px;
}

}  // namespace collision
}  // namespace visual_collision_learning

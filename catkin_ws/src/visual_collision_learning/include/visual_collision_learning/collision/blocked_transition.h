#pragma once

#include <Eigen/Core>

#include "visual_collision_learning/collision/config_error.h"

namespace visual_collision_learning {
namespace collision {

/// Parameters of isBlockedTransition().
struct BlockedTransitionConfig {
  /// The command must move the body at least this far by the Jacobian model, |J dq| >= it [px], in (0, 1e4]; a
  /// smaller command cannot be told from image noise and is never called blocked.
  double min_expected_motion_px = 4.0;
  /// The body counts as still when |observed| <= max_still_fraction * |J dq|, in [0, 1).
  double max_still_fraction = 0.25;
  /// ... or when |observed| < still_px [px], in [0, 1e4] (0 disables this test).
  double still_px = 1.5;

  /// Throws ConfigError naming the first field out of range ("collision.blocked.<field>").
  void validate() const;
};

/// True when a command was blocked, decided from the image alone: it should have moved the body visibly and the
/// body did not move,
/// \f[ \|{\bf J}\Delta{\bf q}\| \ge m \;\wedge\; \left( \|\Delta{\bf x}_{obs}\| \le f \|{\bf J}\Delta{\bf q}\|
///     \;\vee\; \|\Delta{\bf x}_{obs}\| < s \right) \f]
/// with m = min_expected_motion_px, f = max_still_fraction, s = still_px.
/// @param predicted_motion_px J(q) dq, the motion Eq. 5 predicts [px]
/// @param observed_motion_px x(t + dt) - x(t), the motion seen [px]
/// @throws std::invalid_argument when a vector is not finite; ConfigError when config is out of range.
bool isBlockedTransition(const Eigen::Vector2d& predicted_motion_px, const Eigen::Vector2d& observed_motion_px,
                         const BlockedTransitionConfig& config = BlockedTransitionConfig());

}  // namespace collision
}  // namespace visual_collision_learning

#pragma once

#include <Eigen/Core>
#include <limits>

namespace visual_collision_learning {
namespace collision {

/// One state transition of the arm as a state-transition model sees it (paper §3.3): the body position before a
/// motor command, the posture it was given at and the command itself. The observed position after the command,
/// x(t + dt), is what the models are judged against (ModelSwitcher::evaluate), not part of the transition.
struct Transition {
  /// x(t): image position of the body before the command [px], e.g. the body cluster's centroid.
  Eigen::Vector2d x = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  /// q(t): joint angles before the command [rad], where the image Jacobian is looked up.
  Eigen::Vector2d q = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  /// Delta q(t): the commanded joint displacement [rad] (what the arm was asked to do, not what it did).
  Eigen::Vector2d dq = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());

  /// True when x, q and dq are all finite.
  bool isFinite() const { return x.allFinite() && q.allFinite() && dq.allFinite(); }
};

}  // namespace collision
}  // namespace visual_collision_learning

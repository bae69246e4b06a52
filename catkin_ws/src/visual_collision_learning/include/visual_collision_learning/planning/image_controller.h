#pragma once

#include "visual_collision_learning/jacobian/jacobian_grid.h"

#include <Eigen/Core>

#include <string>

namespace visual_collision_learning {
namespace planning {

/// How the controller turns an image step into a joint step.
struct ControllerConfig {
  double damping = 5.0;           ///< of the Jacobian's inverse [px/rad], >= 0 (jacobian::dampedInverse)
  double max_joint_step = 0.0873; ///< a larger step is scaled down to this on its largest joint [rad], in (0, pi]

  /// Throws ConfigError naming the first field out of range ("planning.controller.<field>").
  void validate() const;
};

/// One control step.
struct ControlStep {
  bool ok = false;
  std::string reason;                        ///< why not, when not ok
  Eigen::Vector2d dx = Eigen::Vector2d::Zero();  ///< the image step asked for [px]
  Eigen::Vector2d dq = Eigen::Vector2d::Zero();  ///< the RELATIVE joint command [rad]
  bool scaled = false;                       ///< dq was scaled down to max_joint_step
};

/// The paper's controller (§3.4): dq = J(q)^+ dx with the damped inverse of the learnt Jacobian at posture q, for
/// the image step dx = to_px - from_px (towards the next cell's centre from where the body is). Never throws for
/// bad data: a non-finite input or a grid without a valid cell give ok = false with the reason.
ControlStep controlStep(const jacobian::JacobianGrid& grid, const Eigen::Vector2d& q, const Eigen::Vector2d& from_px,
                        const Eigen::Vector2d& to_px, const ControllerConfig& config = ControllerConfig());

}  // namespace planning
}  // namespace visual_collision_learning

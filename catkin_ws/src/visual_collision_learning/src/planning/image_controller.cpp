#include "visual_collision_learning/planning/image_controller.h"

#include "visual_collision_learning/jacobian/damped_inverse.h"
#include "visual_collision_learning/planning/config_error.h"

#include <cmath>

namespace visual_collision_learning {
namespace planning {

void ControllerConfig::validate() const {
  const std::string p = "planning.controller.";
  if (!(damping >= 0 && std::isfinite(damping))) throw ConfigError(p + "damping", mustBe(">= 0 px/rad", damping));
  if (!(max_joint_step > 0 && max_joint_step <= M_PI)) throw ConfigError(p + "max_joint_step", mustBe("in (0, pi] rad", max_joint_step));
}

ControlStep controlStep(const jacobian::JacobianGrid& grid, const Eigen::Vector2d& q, const Eigen::Vector2d& from_px,
                        const Eigen::Vector2d& to_px, const ControllerConfig& config) {
  config.validate();
  ControlStep out;
  if (!q.allFinite() || !from_px.allFinite() || !to_px.allFinite()) {
    out.reason = "a posture or pixel is not finite";
    return out;
  }
  const jacobian::JacobianLookup J = grid.lookup(q);
  if (!J.valid) {
    out.reason = "no valid Jacobian cell: learn the grid first (jacobian_learning)";
    return out;
  }
  out.dx = to_px - from_px;
  try {
    out.dq = jacobian::dampedInverse(J.J, config.damping) * out.dx;
  } catch (const std::exception& e) {
    out.reason = std::string("the Jacobian at q cannot be inverted: ") + e.what();
    return out;
  }
  const double largest = out.dq.cwiseAbs().maxCoeff();
  if (largest > config.max_joint_step) {
    out.dq *= config.max_joint_step / largest;
    out.scaled = true;
  }
  out.ok = out.dq.allFinite();
  if (!out.ok) out.reason = "the joint step is not finite";
  return out;
}

}  // namespace planning
}  // namespace visual_collision_learning

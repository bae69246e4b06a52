#pragma once

#include "visual_collision_learning/sim/arm_kinematics.h"
#include "visual_collision_learning/sim/pinhole_camera.h"

#include <Eigen/Core>

namespace visual_collision_learning {
namespace experiment {

/// The exact image Jacobian [px/rad] of a point fixed to link `link` (1 or 2), given in that link's frame,
/// at posture q: \f[ J = \frac{\partial \pi}{\partial X} \left[ z \times (X - o_1),\; z \times (X - o_2) \right] \f]
/// with the second column zero for a point on link 1 (joint 2 does not move it).
Eigen::Matrix2d trueImageJacobian(const sim::ArmKinematics& kinematics, const sim::PinholeCamera& camera, int link,
                                  const Eigen::Vector3d& point_in_link, const Eigen::Vector2d& q);

/// \f[ \| J_{est} - J_{true} \|_F / \| J_{true} \|_F \f]
double relativeError(const Eigen::Matrix2d& estimate, const Eigen::Matrix2d& truth);

}  // namespace experiment
}  // namespace visual_collision_learning

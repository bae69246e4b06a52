#pragma once

#include <Eigen/Core>

namespace visual_collision_learning {
namespace jacobian {

/// Damped least-squares inverse of an image Jacobian J [px/rad] (Levenberg-Marquardt / Nakamura-Hanafusa):
/// \f[ {\bf J}^{\#}_\lambda = {\bf J}^T ({\bf J} {\bf J}^T + \lambda^2 {\bf I})^{-1} \f]
/// [rad/px]. Each singular value sigma of J becomes sigma / (sigma^2 + lambda^2) <= 1 / (2 lambda), so a joint
/// step dq = J#_lambda dx stays bounded by |dx| / (2 lambda) even at a singular J; for sigma >> lambda it is ~1/sigma,
/// the plain inverse.
/// @param lambda damping [px/rad], finite and >= 0; 0 gives J^-1 itself.
/// @throws std::invalid_argument when lambda is negative or not finite, or J is not finite; std::domain_error when
/// lambda = 0 and J J^T is singular.
Eigen::Matrix2d dampedInverse(const Eigen::Matrix2d& J, double lambda);

}  // namespace jacobian
}  // namespace visual_collision_learning

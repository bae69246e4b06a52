#include "visual_collision_learning/jacobian/damped_inverse.h"

#include <Eigen/LU>

#include <cmath>
#include <stdexcept>

namespace visual_collision_learning {
namespace jacobian {

Eigen::Matrix2d dampedInverse(const Eigen::Matrix2d& J, double lambda) {
  if (!(std::isfinite(lambda) && lambda >= 0.0)) {
    throw std::invalid_argument("dampedInverse: lambda must be finite and >= 0, got " + std::to_string(lambda));
  }
  if (!J.allFinite()) throw std::invalid_argument("dampedInverse: J is not finite");
  const Eigen::Matrix2d A = J * J.transpose() + lambda * lambda * Eigen::Matrix2d::Identity();
  // A is symmetric positive semi-definite; positive definite when lambda > 0. Closed-form 2x2 inverse.
  const double det = A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0);
  if (!(det > 0.0) || !std::isfinite(det)) {
    throw std::domain_error("dampedInverse: J J^T + lambda^2 I is singular (lambda = " + std::to_string(lambda) +
                            "); use lambda > 0 near a singular J");
  }
  Eigen::Matrix2d A_inv;
  A_inv << A(1, 1), -A(0, 1), -A(1, 0), A(0, 0);
  return J.transpose() * (A_inv / det);
}

}  // namespace jacobian
}  // namespace visual_collision_learning

#include "visual_collision_learning/jacobian/broyden_update.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace visual_collision_learning {
namespace jacobian {

Eigen::Matrix2d broydenUpdate(const Eigen::Matrix2d& J, const Eigen::Vector2d& dq, const Eigen::Vector2d& dx,
                              double alpha, double min_step_rad) {
  if (!J.allFinite() || !dq.allFinite() || !dx.allFinite()) {
    throw std::invalid_argument("broydenUpdate: J, dq and dx must be finite");
  }
  if (!(alpha >= 0.0 && alpha <= 1.0)) {
    throw std::invalid_argument("broydenUpdate: alpha must be in [0, 1], got " + std::to_string(alpha));
  }
  if (!(min_step_rad >= 0.0)) {
    throw std::invalid_argument("broydenUpdate: min_step_rad must be >= 0, got " + std::to_string(min_step_rad));
  }
  const double dq2 = dq.squaredNorm();
  if (dq2 == 0.0 || dq2 < min_step_rad * min_step_rad) return J;
  return J + alpha * (dx - J * dq) * dq.transpose() / dq2;
}

}  // namespace jacobian
}  // namespace visual_collision_learning

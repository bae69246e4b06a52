#pragma once

#include <Eigen/Core>

#include <limits>

namespace visual_collision_learning {
namespace jacobian {

struct CellJacobianResult;

/// What a JacobianGrid stores for one cell.
struct JacobianCell {
  /// Image Jacobian at the cell's node posture, dx [px] = J dq [rad]; unit px/rad. Finite when valid; NaN (or
  /// anything) when not, and then never used.
  Eigen::Matrix2d J = Eigen::Matrix2d::Constant(std::numeric_limits<double>::quiet_NaN());
  bool valid = false;
  /// Least-squares fit residual of the estimate [px]; NaN when unknown.
  double residual_rms_px = std::numeric_limits<double>::quiet_NaN();
  int samples = 0;  ///< (dq, dx) pairs of the estimate, >= 0
  /// cond(Q) of the estimate (dimensionless); NaN when unknown, +inf when Q was rank-deficient.
  double condition = std::numeric_limits<double>::quiet_NaN();
  int online_updates = 0;  ///< Broyden updates applied since the estimate (OnlineJacobianGrid), >= 0

  /// The cell of an estimate: copies J, valid, residual, samples and condition; online_updates = 0.
  static JacobianCell fromEstimate(const CellJacobianResult& estimate);
};

}  // namespace jacobian
}  // namespace visual_collision_learning

#include "visual_collision_learning/jacobian/cell_jacobian.h"

#include "visual_collision_learning/jacobian/config_error.h"

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace visual_collision_learning {
namespace jacobian {

void CellJacobianParams::validate() const {
  if (!(max_condition >= 1.0)) {  // also refuses NaN; +inf disables the test
    throw ConfigError("cell_jacobian.max_condition", mustBe(">= 1", max_condition));
  }
  if (!(rank_tolerance > 0.0 && rank_tolerance < 1.0)) {
    throw ConfigError("cell_jacobian.rank_tolerance", mustBe("in (0, 1)", rank_tolerance));
  }
}

namespace {

CellJacobianResult invalid(CellJacobianResult r, CellJacobianStatus status, const std::string& reason) {
  r.valid = false;
  r.status = status;
  r.reason = reason;
  return r;
}

}  // namespace

CellJacobianResult estimateCellJacobian(const std::vector<Eigen::Vector2d>& dq, const std::vector<Eigen::Vector2d>& dx,
                                        const CellJacobianParams& params) {
  params.validate();
  if (dq.size() != dx.size()) {
    throw std::invalid_argument("estimateCellJacobian: " + std::to_string(dq.size()) + " joint displacements but " +
                                std::to_string(dx.size()) + " image displacements");
  }
  CellJacobianResult result;
  const int l = static_cast<int>(dq.size());
  result.samples = l;
  if (l < 2) {
    return invalid(result, CellJacobianStatus::kTooFewSamples,
                   "too few samples: " + std::to_string(l) + " (dq, dx) pairs, a 2x2 Jacobian needs at least 2");
  }
  for (int k = 0; k < l; ++k) {
    if (!dq[k].allFinite() || !dx[k].allFinite()) {
      return invalid(result, CellJacobianStatus::kNonFinite,
                     "non-finite input: sample " + std::to_string(k) + " has a NaN or infinite " +
                         (dq[k].allFinite() ? "dx" : "dq"));
    }
  }

  vpMatrix Q(2, static_cast<unsigned int>(l));
  vpMatrix X(2, static_cast<unsigned int>(l));
  for (int k = 0; k < l; ++k) {
    const auto c = static_cast<unsigned int>(k);
    Q[0][c] = dq[k][0];
    Q[1][c] = dq[k][1];
    X[0][c] = dx[k][0];
    X[1][c] = dx[k][1];
  }
  // Q+ = Q^T (Q Q^T)^-1 through the SVD of Q; ViSP drops singular values below rank_tolerance * sigma_max.
  vpMatrix Q_pinv;
  vpColVector sv;
  const unsigned int rank = Q.pseudoInverse(Q_pinv, sv, params.rank_tolerance);
  if (rank < 2) {
    result.condition_of_Q = std::numeric_limits<double>::infinity();
    std::ostringstream why;
    why << "rank-deficient Q: rank " << rank << " < 2, the " << l
        << " displacements do not span both joints (e.g. all along one joint, or zero)";
    return invalid(result, CellJacobianStatus::kRankDeficient, why.str());
  }
  result.condition_of_Q = sv[0] / sv[1];
  if (!(result.condition_of_Q <= params.max_condition)) {
    std::ostringstream why;
    why.precision(6);
    why << "ill-conditioned Q: cond(Q) = " << result.condition_of_Q << " > max_condition = " << params.max_condition;
    return invalid(result, CellJacobianStatus::kIllConditioned, why.str());
  }

  const vpMatrix J = X * Q_pinv;
  Eigen::Matrix2d J_eigen;
  J_eigen << J[0][0], J[0][1], J[1][0], J[1][1];
  double sum_sq = 0.0;
  for (int k = 0; k < l; ++k) sum_sq += (dx[k] - J_eigen * dq[k]).squaredNorm();
  const double residual = std::sqrt(sum_sq / l);
  if (!J_eigen.allFinite() || !std::isfinite(residual)) {
    // Finite inputs of extreme magnitude (~1e154 and up) can still overflow.
    return invalid(result, CellJacobianStatus::kNonFinite, "non-finite result: the inputs overflow double");
  }
  result.J = J_eigen;
  result.residual_rms_px = residual;
  result.valid = true;
  result.status = CellJacobianStatus::kOk;
  result.reason.clear();
  return result;
}

}  // namespace jacobian
}  // namespace visual_collision_learning

#pragma once

#include <Eigen/Core>

#include <limits>
#include <string>
#include <vector>

namespace visual_collision_learning {
namespace jacobian {

/// Why a cell Jacobian estimate is (in)valid.
enum class CellJacobianStatus {
  kOk,
  kTooFewSamples,   ///< fewer than 2 (dq, dx) pairs
  kNonFinite,       ///< a NaN or infinite component in dq or dx
  kRankDeficient,   ///< rank(Q) < 2: the displacements do not span both joints (e.g. all along q1)
  kIllConditioned,  ///< cond(Q) above CellJacobianParams::max_condition
};

/// Parameters of estimateCellJacobian().
struct CellJacobianParams {
  /// Largest accepted condition number of Q, sigma_max / sigma_min (dimensionless), >= 1. A larger one lets
  /// image noise along the weak direction of Q blow up in J by about that factor.
  double max_condition = 1e3;
  /// Singular values of Q below rank_tolerance * sigma_max count as zero (rank test), in (0, 1).
  double rank_tolerance = 1e-12;

  /// Throws ConfigError naming the first field out of range ("cell_jacobian.<field>").
  void validate() const;
};

/// The least-squares image Jacobian of one grid cell.
struct CellJacobianResult {
  bool valid = false;
  CellJacobianStatus status = CellJacobianStatus::kTooFewSamples;
  std::string reason;  ///< empty when valid, else a sentence naming the problem (and the numbers)
  /// Maps a joint displacement [rad] to the image displacement of the body [px]: dx = J dq; unit px/rad.
  /// All NaN when !valid (never zero-filled, so that an unchecked use shows).
  Eigen::Matrix2d J = Eigen::Matrix2d::Constant(std::numeric_limits<double>::quiet_NaN());
  /// sqrt(1/l sum_k |dx_k - J dq_k|^2) [px]; 0 for l = 2 (exactly determined); NaN when !valid.
  double residual_rms_px = std::numeric_limits<double>::quiet_NaN();
  /// cond(Q) = sigma_max / sigma_min (dimensionless); +inf when rank-deficient, NaN when not computed.
  double condition_of_Q = std::numeric_limits<double>::quiet_NaN();
  int samples = 0;  ///< l, the number of (dq, dx) pairs given
};

/// Least-squares image Jacobian from l test displacements tried at one posture (paper §3.2, Eq. 3-4).
///
/// With \f$ {\bf Q} = [\Delta{\bf q}_1 \cdots \Delta{\bf q}_l] \f$ (2 x l, rad) and
/// \f$ {\bf X} = [\Delta{\bf x}_1 \cdots \Delta{\bf x}_l] \f$ (2 x l, px), the J minimising
/// \f$ \| {\bf X} - {\bf J} {\bf Q} \|_F \f$ is
/// \f[ {\bf J}_q = {\bf X} {\bf Q}^T ({\bf Q} {\bf Q}^T)^{-1} = {\bf X} {\bf Q}^{+} \f]
/// computed with ViSP (vpMatrix::pseudoInverse, an SVD). The paper prints Eq. 4 as
/// \f$ {\bf X} ({\bf Q}^T {\bf Q})^{-1} {\bf Q}^T \f$; Q^T Q is l x l of rank <= 2, hence singular for its l = 4,
/// so the form above (the right pseudo-inverse of Q) is the one meant.
///
/// The result is invalid, with a reason, when l < 2, an input is not finite, rank(Q) < 2, or
/// cond(Q) > params.max_condition.
/// @param dq joint displacements [rad]
/// @param dx matching image displacements of the body [px], one per dq
/// @throws std::invalid_argument when dq and dx differ in length; ConfigError when params are out of range.
CellJacobianResult estimateCellJacobian(const std::vector<Eigen::Vector2d>& dq, const std::vector<Eigen::Vector2d>& dx,
                                        const CellJacobianParams& params = CellJacobianParams());

}  // namespace jacobian
}  // namespace visual_collision_learning

#include "visual_collision_learning/jacobian/online_jacobian_grid.h"

#include "visual_collision_learning/jacobian/config_error.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace visual_collision_learning {
namespace jacobian {

void OnlineJacobianParams::validate() const {
  if (!(alpha >= 0.0 && alpha <= 1.0)) throw ConfigError("online_jacobian.alpha", mustBe("in [0, 1]", alpha));
  if (mode != OnlineUpdateMode::kNearest && mode != OnlineUpdateMode::kBilinear) {
    throw ConfigError("online_jacobian.mode", mustBe("kNearest or kBilinear", static_cast<int>(mode)));
  }
  if (!(min_step_rad >= 0.0) || !std::isfinite(min_step_rad)) {
    throw ConfigError("online_jacobian.min_step_rad", mustBe("finite and >= 0 [rad]", min_step_rad));
  }
}

OnlineJacobianGrid::OnlineJacobianGrid(JacobianGrid grid, const OnlineJacobianParams& params)
    : grid_(std::move(grid)), params_(params) {
  params_.validate();
}

OnlineUpdateResult OnlineJacobianGrid::update(const Eigen::Vector2d& q, const Eigen::Vector2d& dq,
                                              const Eigen::Vector2d& dx) {
  if (!q.allFinite() || !dq.allFinite() || !dx.allFinite()) {
    throw std::invalid_argument("OnlineJacobianGrid::update: q, dq and dx must be finite");
  }
  const JacobianGridSpec& spec = grid_.spec();
  OnlineUpdateResult result;
  const JacobianLookup before = grid_.lookup(q);
  result.clamped = before.clamped;
  if (before.valid) result.prediction_error_px = (dx - before.J * dq).norm();
  if (params_.alpha == 0.0 || dq.norm() < params_.min_step_rad || dq.squaredNorm() == 0.0) return result;

  auto apply = [&](int i, int j, double alpha) {
    JacobianCell c = grid_.cell(i, j);
    // Weights below 1e-9 are rounding left over at a node (the lookup snaps them away too): not an update.
    if (!c.valid || alpha <= 1e-9 * params_.alpha) return;
    c.J = broydenUpdate(c.J, dq, dx, alpha, params_.min_step_rad);
    ++c.online_updates;
    grid_.setCell(i, j, c);
    ++result.cells_updated;
  };

  if (params_.mode == OnlineUpdateMode::kNearest) {
    const Eigen::Vector2i n = grid_.nearestNode(q);
    apply(n[0], n[1], params_.alpha);
    return result;
  }
  // kBilinear: the lookup's weights (without the snapping, which only matters for exactness at nodes).
  const Eigen::Vector2d qc = q.cwiseMax(spec.q_min).cwiseMin(spec.q_max);
  const Eigen::Vector2d s = spec.step();
  const Eigen::Vector2d uv = (qc - spec.q_min).cwiseQuotient(s);
  const int i0 = std::min(static_cast<int>(std::floor(uv[0])), spec.n1 - 2);
  const int j0 = std::min(static_cast<int>(std::floor(uv[1])), spec.n2 - 2);
  const double t = std::min(std::max(uv[0] - i0, 0.0), 1.0);
  const double u = std::min(std::max(uv[1] - j0, 0.0), 1.0);
  apply(i0, j0, params_.alpha * (1.0 - t) * (1.0 - u));
  apply(i0 + 1, j0, params_.alpha * t * (1.0 - u));
  apply(i0, j0 + 1, params_.alpha * (1.0 - t) * u);
  apply(i0 + 1, j0 + 1, params_.alpha * t * u);
  return result;
}

}  // namespace jacobian
}  // namespace visual_collision_learning

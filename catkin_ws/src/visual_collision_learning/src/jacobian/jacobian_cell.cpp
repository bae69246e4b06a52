#include "visual_collision_learning/jacobian/jacobian_cell.h"

#include "visual_collision_learning/jacobian/cell_jacobian.h"

namespace visual_collision_learning {
namespace jacobian {

JacobianCell JacobianCell::fromEstimate(const CellJacobianResult& estimate) {
  JacobianCell cell;
  cell.J = estimate.J;
  cell.valid = estimate.valid;
  cell.residual_rms_px = estimate.residual_rms_px;
  cell.samples = estimate.samples;
  cell.condition = estimate.condition_of_Q;
  cell.online_updates = 0;
  return cell;
}

}  // namespace jacobian
}  // namespace visual_collision_learning

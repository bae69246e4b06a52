#pragma once

#include "visual_collision_learning/evaluation/error_statistics.h"
#include "visual_collision_learning/jacobian/jacobian_grid.h"
#include "visual_collision_learning/sim/arm_kinematics.h"
#include "visual_collision_learning/sim/pinhole_camera.h"

#include <vector>

namespace visual_collision_learning {
namespace evaluation {

/// Each valid cell's estimate against the exact Jacobian of the tool tip.
struct FixedPointErrors {
  std::vector<double> errors;  ///< one per valid cell, in cell order
  ErrorSummary summary;        ///< of `errors`
};

/// `jacobian.fixed_point`: for every valid cell, \f$ \|J_{est} - J_{tip}\|_F / \|J_{tip}\|_F \f$ with
/// \f$ J_{tip} \f$ the exact image Jacobian (trueImageJacobian) of one material point, the tool tip — the origin
/// of the `tool` frame, (L2, 0, 0) in link 2's frame — at the cell's node posture, seen by `camera`. Unlike the
/// cell errors, the reference does not follow the body the detector happened to pick: a grid that learnt a
/// wandering point fails it.
FixedPointErrors fixedPointErrors(const jacobian::JacobianGrid& grid, const sim::ArmKinematics& kinematics,
                                  const sim::PinholeCamera& camera);

}  // namespace evaluation
}  // namespace visual_collision_learning

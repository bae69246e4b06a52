#pragma once

#include "visual_collision_learning/evaluation/error_statistics.h"
#include "visual_collision_learning/jacobian/jacobian_grid.h"
#include "visual_collision_learning/sim/arm_kinematics.h"
#include "visual_collision_learning/sim/pinhole_camera.h"

#include <Eigen/Core>

#include <vector>

namespace visual_collision_learning {
namespace evaluation {

/// Each valid cell's estimate against the exact Jacobian of one material point.
struct FixedPointErrors {
  std::vector<double> errors;  ///< one per valid cell, in cell order
  ErrorSummary summary;        ///< of `errors`
};

/// For every valid cell, \f$ \|J_{est} - J_{X}\|_F / \|J_{X}\|_F \f$ with \f$ J_{X} \f$ the exact image Jacobian
/// (trueImageJacobian) of one material point X — `point_in_link` [m] in the frame of link `link` (1 or 2) — at the
/// cell's node posture, seen by `camera`. Unlike the cell errors, the reference does not follow the body the
/// detector happened to pick: a grid that learnt a wandering point fails it.
/// `jacobian.fixed_point` is the tool tip, `jacobian.tracked_point` the tracked body's mean material point.
/// @throws std::invalid_argument when `link` is neither 1 nor 2.
FixedPointErrors fixedPointErrors(const jacobian::JacobianGrid& grid, const sim::ArmKinematics& kinematics,
                                  const sim::PinholeCamera& camera, int link, const Eigen::Vector3d& point_in_link);

/// The tool tip: the origin of the `tool` frame, (L2, 0, 0) in link 2's frame [m].
Eigen::Vector3d toolTipInLink2(const sim::ArmKinematics& kinematics);

/// `jacobian.fixed_point`: fixedPointErrors() of the tool tip (link 2, toolTipInLink2()).
FixedPointErrors fixedPointErrors(const jacobian::JacobianGrid& grid, const sim::ArmKinematics& kinematics,
                                  const sim::PinholeCamera& camera);

}  // namespace evaluation
}  // namespace visual_collision_learning

#include "visual_collision_learning/evaluation/fixed_point_evaluation.h"

#include "visual_collision_learning/evaluation/jacobian_evaluation.h"

#include <stdexcept>

namespace visual_collision_learning {
namespace evaluation {

FixedPointErrors fixedPointErrors(const jacobian::JacobianGrid& grid, const sim::ArmKinematics& kinematics,
                                  const sim::PinholeCamera& camera, int link, const Eigen::Vector3d& point_in_link) {
  // Checked here too: a grid without valid cells would never call trueImageJacobian, and a wrong link go unseen.
  if (link != 1 && link != 2) throw std::invalid_argument("fixedPointErrors: link must be 1 or 2");
  const jacobian::JacobianGridSpec& spec = grid.spec();
  FixedPointErrors out;
  for (int i = 0; i < spec.n1; ++i) {
    for (int j = 0; j < spec.n2; ++j) {
      const jacobian::JacobianCell& cell = grid.cell(i, j);
      if (!cell.valid) continue;
      const Eigen::Matrix2d truth = trueImageJacobian(kinematics, camera, link, point_in_link, spec.nodePosture(i, j));
      out.errors.push_back(relativeError(cell.J, truth));
    }
  }
  out.summary = summarize(out.errors);
  return out;
}

Eigen::Vector3d toolTipInLink2(const sim::ArmKinematics& kinematics) {
  return Eigen::Vector3d(kinematics.config().link_length[1], 0.0, 0.0);
}

FixedPointErrors fixedPointErrors(const jacobian::JacobianGrid& grid, const sim::ArmKinematics& kinematics,
                                  const sim::PinholeCamera& camera) {
  return fixedPointErrors(grid, kinematics, camera, 2, toolTipInLink2(kinematics));
}

}  // namespace evaluation
}  // namespace visual_collision_learning

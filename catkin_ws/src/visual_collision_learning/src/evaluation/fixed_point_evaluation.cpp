#include "visual_collision_learning/evaluation/fixed_point_evaluation.h"

#include "visual_collision_learning/evaluation/jacobian_evaluation.h"

namespace visual_collision_learning {
namespace evaluation {

FixedPointErrors fixedPointErrors(const jacobian::JacobianGrid& grid, const sim::ArmKinematics& kinematics,
                                  const sim::PinholeCamera& camera) {
  const jacobian::JacobianGridSpec& spec = grid.spec();
  const Eigen::Vector3d tip_in_link2(kinematics.config().link_length[1], 0.0, 0.0);
  FixedPointErrors out;
  for (int i = 0; i < spec.n1; ++i) {
    for (int j = 0; j < spec.n2; ++j) {
      const jacobian::JacobianCell& cell = grid.cell(i, j);
      if (!cell.valid) continue;
      const Eigen::Matrix2d truth = trueImageJacobian(kinematics, camera, 2, tip_in_link2, spec.nodePosture(i, j));
      out.errors.push_back(relativeError(cell.J, truth));
    }
  }
  out.summary = summarize(out.errors);
  return out;
}

}  // namespace evaluation
}  // namespace visual_collision_learning

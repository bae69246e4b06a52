#include "visual_collision_learning/jacobian/test_displacements.h"

#include "visual_collision_learning/jacobian/jacobian_grid_spec.h"

#include <cmath>
#include <stdexcept>

namespace visual_collision_learning {
namespace jacobian {

namespace {
constexpr double kLimitSlackRad = 1e-6;
}  // namespace

std::vector<Eigen::Vector2d> axisTestDisplacements(double dq1_rad, double dq2_rad) {
  if (!(std::isfinite(dq1_rad) && dq1_rad > 0.0) || !(std::isfinite(dq2_rad) && dq2_rad > 0.0)) {
    throw std::invalid_argument("axisTestDisplacements: dq1_rad and dq2_rad must be finite and > 0");
  }
  return {Eigen::Vector2d(dq1_rad, 0.0), Eigen::Vector2d(-dq1_rad, 0.0), Eigen::Vector2d(0.0, dq2_rad),
          Eigen::Vector2d(0.0, -dq2_rad)};
}

std::vector<Eigen::Vector2d> defaultTestDisplacements() { return axisTestDisplacements(degToRad(5.0), degToRad(10.0)); }

std::vector<Eigen::Vector2d> nodeTestDisplacements(const JacobianGridSpec& spec, int i, int j, double dq1_rad,
                                                   double dq2_rad) {
  const Eigen::Vector2d node = spec.nodePosture(i, j);
  std::vector<Eigen::Vector2d> tests = axisTestDisplacements(dq1_rad, dq2_rad);
  for (Eigen::Vector2d& dq : tests) {
    for (int axis = 0; axis < 2; ++axis) {
      const double to = node[axis] + dq[axis];
      // A micro-radian of slack: a test size written with 7 digits (config/experiment.yaml) that overshoots the
      // limit by 4e-8 rad is still the full-size test onto the limit's node, not a half-size one inward.
      if (to > spec.q_max[axis] + kLimitSlackRad || to < spec.q_min[axis] - kLimitSlackRad) dq[axis] *= -0.5;
    }
  }
  return tests;
}

}  // namespace jacobian
}  // namespace visual_collision_learning

#pragma once

#include "visual_collision_learning/jacobian/jacobian_grid.h"

#include <Eigen/Core>

namespace visual_collision_learning {
namespace planning {
namespace test {

/// A 2 x 2 Jacobian grid over [lo, hi]^2 rad with J in every cell (every cell invalid when !valid): the bilinear
/// lookup gives J everywhere.
inline jacobian::JacobianGrid uniformJacobianGrid(const Eigen::Matrix2d& J, double lo, double hi, bool valid = true) {
  jacobian::JacobianGridSpec spec;
  spec.n1 = 2;
  spec.n2 = 2;
  spec.q_min = Eigen::Vector2d(lo, lo);
  spec.q_max = Eigen::Vector2d(hi, hi);
  jacobian::JacobianGrid g(spec);
  if (!valid) return g;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      jacobian::JacobianCell cell;
      cell.J = J;
      cell.valid = true;
      cell.samples = 4;
      g.setCell(i, j, cell);
    }
  }
  return g;
}

}  // namespace test
}  // namespace planning
}  // namespace visual_collision_learning

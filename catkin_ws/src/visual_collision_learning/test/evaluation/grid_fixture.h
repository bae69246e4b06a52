#pragma once

#include "visual_collision_learning/jacobian/jacobian_grid.h"

#include <Eigen/Core>

namespace visual_collision_learning {
namespace evaluation {
namespace test {

/// A 2 x 2 grid with nodes at q = (0 or 1, 0 or 1) rad [or (0 or `span`, ...)], every cell invalid.
inline jacobian::JacobianGrid twoByTwoGrid(double span = 1.0) {
  jacobian::JacobianGridSpec spec;
  spec.n1 = 2;
  spec.n2 = 2;
  spec.q_min = Eigen::Vector2d(0.0, 0.0);
  spec.q_max = Eigen::Vector2d(span, span);
  return jacobian::JacobianGrid(spec);
}

inline void setValid(jacobian::JacobianGrid& grid, int i, int j, const Eigen::Matrix2d& J) {
  jacobian::JacobianCell cell;
  cell.J = J;
  cell.valid = true;
  cell.samples = 4;
  grid.setCell(i, j, cell);
}

/// Every cell valid with the same J: the bilinear lookup gives J everywhere.
inline jacobian::JacobianGrid uniformGrid(const Eigen::Matrix2d& J) {
  jacobian::JacobianGrid grid = twoByTwoGrid();
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) setValid(grid, i, j, J);
  }
  return grid;
}

}  // namespace test
}  // namespace evaluation
}  // namespace visual_collision_learning

#include "visual_collision_learning/evaluation/cell_error_accumulator.h"

#include <cmath>

namespace visual_collision_learning {
namespace evaluation {

CellErrors CellErrorAccumulator::evaluate(const jacobian::JacobianGrid& grid) const {
  const jacobian::JacobianGridSpec& spec = grid.spec();
  CellErrors out;
  out.cells = spec.cellCount();
  for (int i = 0; i < spec.n1; ++i) {
    std::vector<double> row;
    for (int j = 0; j < spec.n2; ++j) {
      const Eigen::Vector2d node = spec.nodePosture(i, j);
      Eigen::Matrix2d qqt = Eigen::Matrix2d::Zero(), xqt = Eigen::Matrix2d::Zero();
      int n = 0;
      for (std::uint32_t id : probes_) {  // in id order, so that the sums are the same from run to run
        const auto t = samples_.find(id);
        if (t == samples_.end() || (t->second.q - node).cwiseAbs().maxCoeff() > kNodeTolerance) continue;
        const Eigen::Vector2d& dq = t->second.dq;
        qqt += dq * dq.transpose();
        xqt += (t->second.J * dq) * dq.transpose();
        ++n;
      }
      const jacobian::JacobianCell& cell = grid.cell(i, j);
      double e = std::nan("");
      if (cell.valid) {
        ++out.valid_cells;
        if (n >= 2 && std::abs(qqt.determinant()) > 1e-12) {
          e = relativeError(cell.J, Eigen::Matrix2d(xqt * qqt.inverse()));
          out.errors.push_back(e);
        }
      }
      row.push_back(e);
    }
    out.by_cell.push_back(row);
  }
  out.summary = summarize(out.errors);
  return out;
}

}  // namespace evaluation
}  // namespace visual_collision_learning

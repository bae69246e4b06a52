#pragma once

#include "visual_collision_learning/evaluation/error_statistics.h"
#include "visual_collision_learning/evaluation/jacobian_evaluation.h"
#include "visual_collision_learning/jacobian/jacobian_grid.h"

#include <cstdint>
#include <map>
#include <set>
#include <vector>

namespace visual_collision_learning {
namespace evaluation {

/// Each valid cell's estimate against its reference.
struct CellErrors {
  int cells = 0;        ///< n1 n2
  int valid_cells = 0;  ///< cells the estimator made valid
  /// \f$ \|J_{est} - J_{ref}\|_F / \|J_{ref}\|_F \f$ of the valid cells with a reference, in cell order.
  std::vector<double> errors;
  std::vector<std::vector<double>> by_cell;  ///< [i][j], NaN when invalid or without a reference
  ErrorSummary summary;                      ///< of `errors`
};

/// The per-cell errors of the `jacobian` block (cells, valid_cells, cells_with_truth, median_rel_error,
/// p90_rel_error, cell_rel_error).
///
/// Each learning probe's body may be another part of the arm (the paper's §4.5), so the reference of a cell is
/// the least-squares fit to the exact motions \f$ J_{true,s} \Delta q_s \f$ of each probe's own body point:
/// \f[ J_{ref} = \Big(\sum_s J_{true,s} \Delta q_s \Delta q_s^T\Big) \Big(\sum_s \Delta q_s \Delta q_s^T\Big)^{-1} \f]
/// over the probes that start within kNodeTolerance of the cell's node — what the estimator would find from
/// perfect observations of the same points. A cell has a reference with >= 2 such probes and a regular sum.
class CellErrorAccumulator {
 public:
  static constexpr double kNodeTolerance = 1e-3;  ///< max |q - node| per joint [rad] for a probe of that node

  void addProbe(std::uint32_t id) { probes_.insert(id); }
  /// The exact Jacobian of command `id`'s body point (trueJacobianSample()); any command, probe or not.
  void addTrueSample(std::uint32_t id, const TrueJacobianSample& sample) { samples_[id] = sample; }
  int probes() const { return static_cast<int>(probes_.size()); }

  CellErrors evaluate(const jacobian::JacobianGrid& grid) const;

 private:
  std::set<std::uint32_t> probes_;
  std::map<std::uint32_t, TrueJacobianSample> samples_;
};

}  // namespace evaluation
}  // namespace visual_collision_learning

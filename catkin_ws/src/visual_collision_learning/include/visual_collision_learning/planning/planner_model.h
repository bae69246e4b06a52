#pragma once

#include "visual_collision_learning/planning/grid_planner.h"

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace visual_collision_learning {
namespace planning {

/// A planner model file could not be read: what() reads "planner model file '<path>': <problem>".
class PlannerModelFileError : public std::runtime_error {
 public:
  PlannerModelFileError(const std::string& path, const std::string& problem)
      : std::runtime_error("planner model file '" + path + "': " + problem), path_(path) {}
  /// The file that was refused.
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

constexpr const char* kPlannerModelFormat = "vcl_planner_model";
constexpr int kPlannerModelFormatVersion = 1;

/// What the planner learnt in a run: its image grid (the extent of the body positions seen while learning) and the
/// transitions found blocked (switched to the static model, Eq. 6), so that a later run plans around them at once.
struct PlannerModel {
  ImageGrid grid;
  std::vector<std::pair<int, Action>> blocked;  ///< (cell, action)
};

/// Writes `model` as YAML text ending in a checksum line, e.g.
/// \code
/// # visual_collision_learning planner model (image grid in px, blocked transitions by cell and action)
/// format: vcl_planner_model
/// version: 1
/// grid: {x_min: 141.3, x_max: 389.1, y_min: 77.8, y_max: 266.6, m1: 10, m2: 10}
/// blocked_count: 1
/// blocked:
///   - {cell: 34, action: right}
/// checksum_fnv1a64: 0123456789abcdef
/// \endcode
/// to "<path>.tmp.<pid>", then renamed over path: a crash leaves the old file or the new one.
/// @throws std::runtime_error naming the file when it cannot be written.
void savePlannerModel(const PlannerModel& model, const std::string& path);

/// Why a model whose grid is `file` cannot serve a planner configured for m1 x m2 cells and, when `fixed` is given,
/// for that very grid (extent within 1e-9 px): "for another grid: ..." naming both, or "" when it fits.
std::string gridMismatch(const ImageGrid& file, int m1, int m2, const ImageGrid* fixed);

/// Reads a file written by savePlannerModel(), read-only. @throws PlannerModelFileError when it is missing, not
/// this format or version, truncated, malformed, out of range (the grid, a cell, an action, a transition off the
/// grid), or its checksum fails.
PlannerModel loadPlannerModel(const std::string& path);

}  // namespace planning
}  // namespace visual_collision_learning

#include "visual_collision_learning/evaluation/jacobian_accumulator.h"

namespace visual_collision_learning {
namespace evaluation {

Json JacobianAccumulator::block(const jacobian::JacobianGrid& grid,
                               const std::optional<MaterialPoint>& tracked_point) const {
  const CellErrors cells = cells_.evaluate(grid);
  const PredictionErrors predictions = predictions_.evaluate();
  const HeldOutErrors held_out = held_out_.evaluate(grid);
  const SequentialErrors sequential = sequential_.evaluate(grid);
  const FixedPointErrors fixed_point = fixedPointErrors(grid, kinematics_, camera_);

  Json block = Json::object();
  block["cells"] = cells.cells;
  block["valid_cells"] = cells.valid_cells;
  block["cells_with_truth"] = cells.summary.count;
  block["median_rel_error"] = cells.summary.median;
  block["p90_rel_error"] = cells.summary.p90;
  // Was the scalar `held_out` until `held_out` became the object below: the estimator's own held-out predictions.
  block["held_out_count"] = predictions.batch_count;
  block["prediction_median_rel_error"] = predictions.batch_median;
  block["online_prediction_median_rel_error"] = predictions.online_median;
  block["online_predictions"] = predictions.online_count;

  Json h = Json::object();
  h["planned"] = held_out.planned;
  h["used"] = held_out.used;
  h["median_rel_error"] = held_out.rel.median;
  h["p90_rel_error"] = held_out.rel.p90;
  h["median_abs_error_px"] = held_out.median_abs_error_px;
  block["held_out"] = h;

  Json s = Json::object();
  s["commands"] = sequential.commands;
  s["used"] = sequential.used;
  s["median_rel_error"] = sequential.rel.median;
  s["p90_rel_error"] = sequential.rel.p90;
  block["sequential"] = s;

  Json f = Json::object();
  f["median_rel_error"] = fixed_point.summary.median;
  f["p90_rel_error"] = fixed_point.summary.p90;
  block["fixed_point"] = f;

  if (tracked_point) {
    // The point the tracker keeps to, fixed on its link: what a grid learnt from the tracked body should predict.
    const FixedPointErrors tracked =
        fixedPointErrors(grid, kinematics_, camera_, tracked_point->link, tracked_point->in_link);
    Json t = Json::object();
    t["median_rel_error"] = tracked.summary.median;
    t["p90_rel_error"] = tracked.summary.p90;
    block["tracked_point"] = t;
  }

  Json cell_errors = Json::array();
  for (const std::vector<double>& row : cells.by_cell) {
    Json r = Json::array();
    for (double e : row) r.push_back(e);
    cell_errors.push_back(r);
  }
  block["cell_rel_error"] = cell_errors;
  return block;
}

}  // namespace evaluation
}  // namespace visual_collision_learning

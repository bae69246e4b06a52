#pragma once

#include "visual_collision_learning/common/json.h"
#include "visual_collision_learning/evaluation/cell_error_accumulator.h"
#include "visual_collision_learning/evaluation/command_observation.h"
#include "visual_collision_learning/evaluation/fixed_point_evaluation.h"
#include "visual_collision_learning/evaluation/held_out_accumulator.h"
#include "visual_collision_learning/evaluation/prediction_accumulator.h"
#include "visual_collision_learning/evaluation/sequential_accumulator.h"
#include "visual_collision_learning/evaluation/surface_point.h"
#include "visual_collision_learning/jacobian/jacobian_grid.h"
#include "visual_collision_learning/sim/arm_kinematics.h"
#include "visual_collision_learning/sim/pinhole_camera.h"

#include <cstdint>
#include <optional>

namespace visual_collision_learning {
namespace evaluation {

/// The `jacobian` block of metrics.json: the learnt grid (paper §3.2) against ground truth, from plain inputs —
/// probe ids by driver phase, per-command observations (CommandObservation), the exact Jacobians of the bodies
/// followed (TrueJacobianSample), the estimator's own predictions (PredictionSample) — and the final batch grid.
///
/// Keys: cells, valid_cells, cells_with_truth, median_rel_error, p90_rel_error (CellErrorAccumulator);
/// held_out_count, prediction_median_rel_error, online_prediction_median_rel_error, online_predictions
/// (PredictionAccumulator); held_out.{planned, used, median_rel_error, p90_rel_error, median_abs_error_px}
/// (HeldOutAccumulator); sequential.{commands, used, median_rel_error, p90_rel_error} (SequentialAccumulator);
/// fixed_point.{median_rel_error, p90_rel_error} (fixedPointErrors of the tool tip);
/// tracked_point.{median_rel_error, p90_rel_error} (fixedPointErrors of the tracked body's mean material point, only
/// when block() is given one); cell_rel_error ([i][j], null where none).
/// Errors are dimensionless ratios, NaN (null) when there is nothing to measure.
class JacobianAccumulator {
 public:
  /// The ground truth of the tool-tip reference: the scene's arm and its left camera.
  JacobianAccumulator(const sim::ArmConfig& arm, const sim::PinholeCamera& camera) : kinematics_(arm), camera_(camera) {}

  /// A probe of phase "jacobian_learning": its true sample enters the cell references.
  void addLearningProbe(std::uint32_t id) { cells_.addProbe(id); }
  /// A probe of phase "jacobian_prediction".
  void addHeldOutProbe(std::uint32_t id) {
    predictions_.addProbe(id);
    held_out_.addProbe(id);
  }
  /// A probe of phase "jacobian_sequence".
  void addSequenceProbe(std::uint32_t id) { sequential_.addProbe(id); }

  void addObservation(const CommandObservation& observation) {
    held_out_.addObservation(observation);
    sequential_.addObservation(observation);
  }
  void addTrueSample(std::uint32_t id, const TrueJacobianSample& sample) { cells_.addTrueSample(id, sample); }
  void addPrediction(std::uint32_t id, const PredictionSample& sample) { predictions_.addPrediction(id, sample); }

  /// Something to write: learning probes (the grid comes from the caller).
  bool hasData() const { return cells_.probes() > 0; }
  /// @param tracked_point the reference of `tracked_point` (BodyTrackingAccumulator::meanPoint() of body_tracking);
  ///        nullopt: no `tracked_point` key.
  Json block(const jacobian::JacobianGrid& grid,
             const std::optional<MaterialPoint>& tracked_point = std::nullopt) const;

 private:
  sim::ArmKinematics kinematics_;
  sim::PinholeCamera camera_;
  CellErrorAccumulator cells_;
  PredictionAccumulator predictions_;
  HeldOutAccumulator held_out_;
  SequentialAccumulator sequential_;
};

}  // namespace evaluation
}  // namespace visual_collision_learning

#pragma once

#include "visual_collision_learning/evaluation/error_statistics.h"

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <map>
#include <set>

namespace visual_collision_learning {
namespace evaluation {

/// What the Jacobian estimator itself predicted for one command before learning from it
/// (jacobian_estimator/predictions): all in px, NaN where it had no prediction.
struct PredictionSample {
  Eigen::Vector2d observed;  ///< the body displacement the body detector saw
  Eigen::Vector2d batch;     ///< J_batch(q) dq
  Eigen::Vector2d online;    ///< J_online(q) dq
};

/// The estimator's own figures on the held-out commands.
struct PredictionErrors {
  int batch_count = 0;   ///< held-out probes with a batch prediction and a non-zero observed displacement
  double batch_median = std::numeric_limits<double>::quiet_NaN();   ///< upper median of |dx_batch - dx_obs| / |dx_obs|
  int online_count = 0;
  double online_median = std::numeric_limits<double>::quiet_NaN();  ///< the same for dx_online
};

/// The `jacobian` block's keys held_out_count, prediction_median_rel_error, online_prediction_median_rel_error
/// and online_predictions: the estimator's predictions on the held-out probes, as reported by the estimator.
/// (The evaluator's own held-out figures, from the final grid and every planned probe, are HeldOutAccumulator's.)
class PredictionAccumulator {
 public:
  void addProbe(std::uint32_t id) { probes_.insert(id); }
  void addPrediction(std::uint32_t id, const PredictionSample& sample) { samples_[id] = sample; }
  PredictionErrors evaluate() const;

 private:
  std::set<std::uint32_t> probes_;
  std::map<std::uint32_t, PredictionSample> samples_;
};

}  // namespace evaluation
}  // namespace visual_collision_learning

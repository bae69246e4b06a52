#include "visual_collision_learning/evaluation/prediction_accumulator.h"

#include <vector>

namespace visual_collision_learning {
namespace evaluation {

PredictionErrors PredictionAccumulator::evaluate() const {
  std::vector<double> batch, online;
  for (std::uint32_t id : probes_) {
    const auto p = samples_.find(id);
    if (p == samples_.end()) continue;
    const Eigen::Vector2d& obs = p->second.observed;
    if (!(obs.norm() >= 1e-9)) continue;
    if (p->second.batch.allFinite()) batch.push_back((p->second.batch - obs).norm() / obs.norm());
    if (p->second.online.allFinite()) online.push_back((p->second.online - obs).norm() / obs.norm());
  }
  PredictionErrors out;
  out.batch_count = static_cast<int>(batch.size());
  out.batch_median = upperMedian(batch);
  out.online_count = static_cast<int>(online.size());
  out.online_median = upperMedian(online);
  return out;
}

}  // namespace evaluation
}  // namespace visual_collision_learning

#include "visual_collision_learning/evaluation/timing_accumulator.h"

#include "visual_collision_learning/evaluation/error_statistics.h"

namespace visual_collision_learning {
namespace evaluation {

Json TimingAccumulator::block(double wall_s) const {
  Json timing = Json::object();
  timing["wall_s"] = wall_s;
  timing["frames"] = static_cast<double>(feature_ms_.size());
  const double fe = upperMedian(feature_ms_), bd = upperMedian(body_ms_), sift = upperMedian(bare_sift_ms_);
  timing["feature_extraction_ms"] = fe;
  timing["body_detection_ms"] = bd;
  timing["pipeline_ms"] = fe + bd;
  timing["bare_sift_ms"] = sift;
  timing["pipeline_to_sift_ratio"] = (fe + bd) / sift;
  Json phases = Json::object();
  for (const auto& kv : phases_) {
    Json p = Json::object();
    p["wall_s"] = kv.second.wall_s;
    p["commands"] = kv.second.commands;
    phases[kv.first] = p;
  }
  timing["phases"] = phases;
  return timing;
}

}  // namespace evaluation
}  // namespace visual_collision_learning

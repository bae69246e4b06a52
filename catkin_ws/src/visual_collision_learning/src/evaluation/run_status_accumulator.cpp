#include "visual_collision_learning/evaluation/run_status_accumulator.h"

namespace visual_collision_learning {
namespace evaluation {

void RunStatusAccumulator::writeTo(Json& root) const {
  root["seed"] = static_cast<int>(seed_);
  root["aborted"] = has_status_ && phase_ == kAborted;
  Json phases = Json::array();
  for (const std::string& p : phases_) phases.push_back(p);
  root["phases"] = phases;
}

}  // namespace evaluation
}  // namespace visual_collision_learning

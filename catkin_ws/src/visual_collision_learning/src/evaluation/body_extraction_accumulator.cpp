#include "visual_collision_learning/evaluation/body_extraction_accumulator.h"

#include "visual_collision_learning/evaluation/by_matcher.h"
#include "visual_collision_learning/evaluation/error_statistics.h"

namespace visual_collision_learning {
namespace evaluation {
namespace {

Json rates(const BodyTally& t) {
  Json b = Json::object();
  b["poses"] = t.poses;
  b["found_rate"] = rate(t.found, t.poses);
  b["around_link_rate"] = rate(t.near, t.poses);
  b["on_link_rate"] = rate(t.on, t.poses);
  return b;
}

}  // namespace

BodyTally BodyExtractionAccumulator::tally(const std::string& matcher) const {
  BodyTally t;
  const auto verdicts = verdicts_.find(matcher);
  for (std::uint32_t id : probes_) {
    ++t.poses;
    if (verdicts == verdicts_.end()) continue;
    const auto v = verdicts->second.find(id);
    if (v == verdicts->second.end()) continue;
    t.found += v->second.found;
    t.near += v->second.near_link;
    t.on += v->second.on_link;
  }
  return t;
}

Json BodyExtractionAccumulator::block(const std::string& primary_matcher) const {
  return matcherBlock(primary_matcher, verdicts_, [this](const std::string& m) { return rates(tally(m)); });
}

}  // namespace evaluation
}  // namespace visual_collision_learning

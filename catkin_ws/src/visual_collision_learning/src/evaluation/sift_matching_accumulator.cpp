#include "visual_collision_learning/evaluation/sift_matching_accumulator.h"

#include "visual_collision_learning/evaluation/by_matcher.h"
#include "visual_collision_learning/evaluation/error_statistics.h"

#include <cmath>

namespace visual_collision_learning {
namespace evaluation {
namespace {

Json rates(const MatchTally& t) {
  Json b = Json::object();
  b["pairs"] = t.pairs;
  b["avg_features"] = t.pairs > 0 ? static_cast<double>(t.counts.features) / t.pairs : std::nan("");
  b["success_rate"] = rate(t.counts.success, t.counts.features);
  b["no_match_rate"] = rate(t.counts.no_match, t.counts.features);
  b["wrong_match_rate"] = rate(t.counts.wrong, t.counts.features);
  // SIFT itself re-detects only part of the hand after a motion; no matcher can do better than this.
  b["repeatable_rate"] = rate(t.counts.repeatable, t.counts.features);
  b["success_of_repeatable_rate"] = rate(t.counts.success, t.counts.repeatable);
  return b;
}

}  // namespace

MatchTally SiftMatchingAccumulator::tally(const std::string& matcher) const {
  MatchTally t;
  const auto counts = counts_.find(matcher);
  if (counts == counts_.end()) return t;
  for (std::uint32_t id : probes_) {
    const auto c = counts->second.find(id);
    if (c == counts->second.end()) continue;
    ++t.pairs;
    t.counts += c->second;
  }
  return t;
}

Json SiftMatchingAccumulator::block(const std::string& primary_matcher) const {
  return matcherBlock(primary_matcher, counts_, [this](const std::string& m) { return rates(tally(m)); },
                      {{"tolerance_px", tolerance_px_}});
}

}  // namespace evaluation
}  // namespace visual_collision_learning

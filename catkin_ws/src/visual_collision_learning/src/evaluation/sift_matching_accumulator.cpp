#include "visual_collision_learning/evaluation/sift_matching_accumulator.h"

#include "visual_collision_learning/evaluation/by_matcher.h"
#include "visual_collision_learning/evaluation/error_statistics.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace visual_collision_learning {
namespace evaluation {
namespace {

/// "1" for 1.0, "1.5" for 1.5: the key of one tolerance under `at_px`.
std::string toleranceKey(double tolerance_px) {
  char key[32];
  std::snprintf(key, sizeof key, "%g", tolerance_px);
  return key;
}

}  // namespace

void SiftMatchingAccumulator::addCounts(const std::string& matcher, std::uint32_t id, const HandMatchCounts& counts,
                                        const std::vector<HandMatchCounts>& at) {
  if (at.size() != tolerances_px_.size()) {
    throw std::invalid_argument("SiftMatchingAccumulator::addCounts: " + std::to_string(at.size()) + " counts for " +
                                std::to_string(tolerances_px_.size()) + " tolerances");
  }
  counts_[matcher][id] = {counts, at};
}

MatchTally SiftMatchingAccumulator::tally(const std::string& matcher) const {
  MatchTally t;
  t.at.resize(tolerances_px_.size());
  const auto counts = counts_.find(matcher);
  if (counts == counts_.end()) return t;
  for (std::uint32_t id : probes_) {
    const auto c = counts->second.find(id);
    if (c == counts->second.end()) continue;
    ++t.pairs;
    t.counts += c->second.headline;
    for (std::size_t k = 0; k < t.at.size(); ++k) t.at[k] += c->second.at[k];
  }
  return t;
}

Json SiftMatchingAccumulator::rates(const MatchTally& t) const {
  Json b = Json::object();
  b["pairs"] = t.pairs;
  b["avg_features"] = t.pairs > 0 ? static_cast<double>(t.counts.features) / t.pairs : std::nan("");
  b["success_rate"] = rate(t.counts.success, t.counts.features);
  b["no_match_rate"] = rate(t.counts.no_match, t.counts.features);
  b["wrong_match_rate"] = rate(t.counts.wrong, t.counts.features);
  // SIFT itself re-detects only part of the hand after a motion; no matcher can do better than this.
  b["repeatable_rate"] = rate(t.counts.repeatable, t.counts.features);
  b["success_of_repeatable_rate"] = rate(t.counts.success, t.counts.repeatable);
  if (tolerances_px_.empty()) return b;
  Json at_px = Json::object();
  for (std::size_t k = 0; k < tolerances_px_.size(); ++k) {
    const HandMatchCounts& c = t.at[k];
    Json r = Json::object();
    r["success_rate"] = rate(c.success, c.features);
    r["no_match_rate"] = rate(c.no_match, c.features);
    r["wrong_match_rate"] = rate(c.wrong, c.features);
    r["repeatable_rate"] = rate(c.repeatable, c.features);
    at_px[toleranceKey(tolerances_px_[k])] = r;
  }
  b["at_px"] = at_px;
  return b;
}

Json SiftMatchingAccumulator::block(const std::string& primary_matcher) const {
  return matcherBlock(primary_matcher, counts_, [this](const std::string& m) { return rates(tally(m)); },
                      {{"tolerance_px", tolerance_px_}});
}

}  // namespace evaluation
}  // namespace visual_collision_learning

#pragma once

#include "visual_collision_learning/common/json.h"
#include "visual_collision_learning/evaluation/body_evaluation.h"

#include <cstdint>
#include <map>
#include <set>
#include <string>

namespace visual_collision_learning {
namespace evaluation {

/// Hand-match counts of one matcher summed over the probes that have them.
struct MatchTally {
  int pairs = 0;  ///< probes with counts
  HandMatchCounts counts;
};

/// The `sift_matching` block of metrics.json (the paper's Table 2): SIFT matches on the hand, right, missing or
/// wrong, over the body-acquisition probes, per matcher. Inputs: probe ids and one HandMatchCounts per
/// (matcher, command id), from evaluateHandMatching().
class SiftMatchingAccumulator {
 public:
  /// @param tolerance_px the tolerance the counts were made with [px], written as `tolerance_px`.
  explicit SiftMatchingAccumulator(double tolerance_px) : tolerance_px_(tolerance_px) {}

  void addProbe(std::uint32_t id) { probes_.insert(id); }
  /// A second count for the same matcher and id replaces the first.
  void addCounts(const std::string& matcher, std::uint32_t id, const HandMatchCounts& counts) {
    counts_[matcher][id] = counts;
  }

  bool hasData() const { return !probes_.empty() && !counts_.empty(); }
  /// Over the probes; a probe without counts is not a pair.
  MatchTally tally(const std::string& matcher) const;

  /// {pairs, avg_features, success_rate, no_match_rate, wrong_match_rate, repeatable_rate,
  /// success_of_repeatable_rate} of `primary_matcher`, then `matcher`, `tolerance_px` and `by_matcher` (the same
  /// seven keys per matcher; the primary matcher is always among them). Rates are over the hand features
  /// (success over the repeatable ones for the last), NaN (null) without features.
  Json block(const std::string& primary_matcher) const;

 private:
  double tolerance_px_;
  std::set<std::uint32_t> probes_;
  std::map<std::string, std::map<std::uint32_t, HandMatchCounts>> counts_;  // by matcher, command id
};

}  // namespace evaluation
}  // namespace visual_collision_learning

#pragma once

#include "visual_collision_learning/common/json.h"
#include "visual_collision_learning/evaluation/body_evaluation.h"

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace visual_collision_learning {
namespace evaluation {

/// Hand-match counts of one matcher summed over the probes that have them.
struct MatchTally {
  int pairs = 0;  ///< probes with counts
  HandMatchCounts counts;             ///< at the headline tolerance
  std::vector<HandMatchCounts> at;    ///< at each of the accumulator's tolerances(), in order
};

/// The `sift_matching` block of metrics.json (the paper's Table 2): SIFT matches on the hand, right, missing or
/// wrong, over the body-acquisition probes, per matcher. Inputs: probe ids and, per (matcher, command id), one
/// HandMatchCounts at the headline tolerance and one at each further tolerance, from evaluateHandMatching().
///
/// The headline tolerance (`match_tolerance_px`, 3 px) is the old reference and stays. It equals the body
/// detector's guided-pass radius, so its success rate partly grades the guided pass by its own radius; the rates
/// at several tolerances (`at_px`) show how much of it depends on where the line is drawn.
class SiftMatchingAccumulator {
 public:
  /// @param tolerance_px the headline tolerance the counts were made with [px], written as `tolerance_px`.
  /// @param tolerances_px the further tolerances [px], written under `at_px` in this order; may be empty.
  explicit SiftMatchingAccumulator(double tolerance_px, std::vector<double> tolerances_px = {})
      : tolerance_px_(tolerance_px), tolerances_px_(std::move(tolerances_px)) {}

  void addProbe(std::uint32_t id) { probes_.insert(id); }
  /// A second count for the same matcher and id replaces the first. `at`: the counts at each of tolerances(), in
  /// order. @throws std::invalid_argument when `at` does not hold one count per tolerance.
  void addCounts(const std::string& matcher, std::uint32_t id, const HandMatchCounts& counts,
                 const std::vector<HandMatchCounts>& at = {});

  /// The further tolerances [px], in the order of `at` (the headline is not among them unless configured so).
  const std::vector<double>& tolerances() const { return tolerances_px_; }
  bool hasData() const { return !probes_.empty() && !counts_.empty(); }
  /// Over the probes; a probe without counts is not a pair.
  MatchTally tally(const std::string& matcher) const;

  /// {pairs, avg_features, success_rate, no_match_rate, wrong_match_rate, repeatable_rate,
  /// success_of_repeatable_rate, at_px} of `primary_matcher`, then `matcher`, `tolerance_px` and `by_matcher` (the
  /// same keys per matcher; the primary matcher is always among them). Rates are over the hand features (success
  /// over the repeatable ones for success_of_repeatable_rate), NaN (null) without features. `at_px` (only with
  /// tolerances()): {"<tolerance, %g>": {success_rate, no_match_rate, wrong_match_rate, repeatable_rate}}, e.g.
  /// "1", "2", "3" for 1, 2 and 3 px.
  Json block(const std::string& primary_matcher) const;

 private:
  struct Counts {
    HandMatchCounts headline;
    std::vector<HandMatchCounts> at;
  };
  Json rates(const MatchTally& t) const;

  double tolerance_px_;
  std::vector<double> tolerances_px_;
  std::set<std::uint32_t> probes_;
  std::map<std::string, std::map<std::uint32_t, Counts>> counts_;  // by matcher, command id
};

}  // namespace evaluation
}  // namespace visual_collision_learning

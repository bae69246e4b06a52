#pragma once

#include "visual_collision_learning/common/json.h"
#include "visual_collision_learning/evaluation/body_evaluation.h"

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace visual_collision_learning {
namespace evaluation {

/// Counts of one matcher over the probes (paper §4.2).
struct BodyTally {
  int poses = 0;  ///< probes planned; a probe without a verdict counts as not found
  int found = 0;
  int near = 0;   ///< around the link
  int on = 0;     ///< on the link
};

/// The `body_extraction` block of metrics.json: how often the body was found, around and on the link, over
/// the body-acquisition probes, for the primary matcher and for each matcher compared in the same run.
///
/// Inputs are plain: the probe ids (in any order, before or after their verdicts) and one verdict per
/// (matcher, command id); commands that are not probes (repositioning) are never scored.
class BodyExtractionAccumulator {
 public:
  void addProbe(std::uint32_t id) { probes_.insert(id); }
  /// A second verdict for the same matcher and id replaces the first.
  void addVerdict(const std::string& matcher, std::uint32_t id, const BodyVerdict& verdict) {
    verdicts_[matcher][id] = verdict;
  }

  int probes() const { return static_cast<int>(probes_.size()); }
  /// Something to write: probes and verdicts.
  bool hasData() const { return !probes_.empty() && !verdicts_.empty(); }
  /// Over the probes; a matcher without verdicts has poses = probes() and nothing found.
  BodyTally tally(const std::string& matcher) const;

  /// {poses, found_rate, around_link_rate, on_link_rate} of `primary_matcher`, then `matcher` (its name) and
  /// `by_matcher` (the same four keys per matcher, by name; the primary matcher is always among them).
  Json block(const std::string& primary_matcher) const;

 private:
  std::set<std::uint32_t> probes_;
  std::map<std::string, std::map<std::uint32_t, BodyVerdict>> verdicts_;  // by matcher, command id
};

}  // namespace evaluation
}  // namespace visual_collision_learning

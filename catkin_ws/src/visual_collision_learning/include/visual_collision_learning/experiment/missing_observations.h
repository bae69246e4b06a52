#pragma once

#include "visual_collision_learning/experiment/ports.h"

#include <cstdint>
#include <string>

namespace visual_collision_learning {
namespace experiment {

/// A phase's count of the learners' answers that never came (a dropped frame, a learner reloaded): each is
/// warned about, naming the topic, the command and the wait; `limit` in a row mean that whatever publishes the
/// topic is gone, and the phase stops with a PortError rather than go on measuring nothing. At the phase's end
/// summary() says how many probes went without, so that no metric is read as if it had them all.
class MissingObservations {
 public:
  /// `what`: e.g. "body observation (body)"; `who`: the question the error ends on, "is <who>?", e.g. "the body
  /// detector running".
  MissingObservations(std::string phase, std::string what, std::string who, int limit);

  /// The answer to command `id`, awaited for timeout_s [s], came (`present`) or not.
  /// @throws PortError when this makes `limit` missing in a row.
  void record(ProgressPort& progress, std::uint32_t id, bool present, double timeout_s);

  int missing() const { return missing_; }
  int recorded() const { return recorded_; }
  /// Warns "<phase>: <missing> of <recorded> probes got no <what>..." when any is missing; silent otherwise.
  void summarise(ProgressPort& progress) const;

 private:
  std::string phase_, what_, who_;
  int limit_;
  int recorded_ = 0, missing_ = 0, in_a_row_ = 0;
  std::uint32_t first_in_a_row_ = 0;
};

}  // namespace experiment
}  // namespace visual_collision_learning

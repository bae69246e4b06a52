#pragma once

#include "visual_collision_learning/common/json.h"

#include <cstdint>
#include <string>
#include <vector>

namespace visual_collision_learning {
namespace evaluation {

/// The top-level keys of metrics.json — `seed`, `aborted`, `phases` — from the driver's last status report.
class RunStatusAccumulator {
 public:
  /// The phase name the driver reports when it gives up.
  static constexpr const char* kAborted = "aborted";

  /// One status report: the run's seed, the phase it is about, every phase of the run in order.
  void update(std::uint32_t seed, const std::string& phase, const std::vector<std::string>& phases) {
    has_status_ = true;
    seed_ = seed;
    phase_ = phase;
    phases_ = phases;
  }

  /// The phase of the last report ("" before any).
  const std::string& phase() const { return phase_; }

  /// seed (0 before any report), aborted (the last report's phase is "aborted"), phases (a list of names).
  void writeTo(Json& root) const;

 private:
  bool has_status_ = false;
  std::uint32_t seed_ = 0;
  std::string phase_;
  std::vector<std::string> phases_;
};

}  // namespace evaluation
}  // namespace visual_collision_learning

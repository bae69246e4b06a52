#include "visual_collision_learning/experiment/missing_observations.h"

#include <cstdio>
#include <stdexcept>

namespace visual_collision_learning {
namespace experiment {

MissingObservations::MissingObservations(std::string phase, std::string what, std::string who, int limit)
    : phase_(std::move(phase)), what_(std::move(what)), who_(std::move(who)), limit_(limit) {
  if (limit_ < 1) throw std::invalid_argument("MissingObservations: limit must be >= 1");
}

void MissingObservations::record(ProgressPort& progress, std::uint32_t id, bool present, double timeout_s) {
  ++recorded_;
  if (present) {
    in_a_row_ = 0;
    return;
  }
  ++missing_;
  if (in_a_row_++ == 0) first_in_a_row_ = id;
  char line[300];
  std::snprintf(line, sizeof(line), "%s: no %s for command %u within %.1f s", phase_.c_str(), what_.c_str(), id,
                timeout_s);
  progress.warn(line);
  if (in_a_row_ >= limit_) {
    std::snprintf(line, sizeof(line), "no %s for %d commands in a row (ids %u..%u, %.1f s each): is %s?",
                  what_.c_str(), in_a_row_, first_in_a_row_, id, timeout_s, who_.c_str());
    throw PortError(line);
  }
}

void MissingObservations::summarise(ProgressPort& progress) const {
  if (missing_ == 0) return;
  char line[300];
  std::snprintf(line, sizeof(line), "%s: %d of %d probes got no %s; they count as not observed, not as skipped",
                phase_.c_str(), missing_, recorded_, what_.c_str());
  progress.warn(line);
}

}  // namespace experiment
}  // namespace visual_collision_learning

#include "visual_collision_learning/experiment/progress_rate.h"

#include "visual_collision_learning/experiment/ports.h"

#include <cmath>
#include <cstdio>

namespace visual_collision_learning {
namespace experiment {

ProgressRate::ProgressRate(Clock clock) : clock_(std::move(clock)), start_s_(clock_()) {}
ProgressRate::ProgressRate(const ProgressPort& port) : ProgressRate([&port] { return port.seconds(); }) {}

double ProgressPort::seconds() const { return ProgressRate::steadySeconds(); }

double ProgressRate::steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string ProgressRate::suffix(std::uint32_t done, std::uint32_t total) const {
  const double elapsed = clock_() - start_s_;
  if (done == 0 || !(elapsed > 0.0)) return "";
  const double rate = done / elapsed;
  char text[80];
  if (done >= total) {
    std::snprintf(text, sizeof(text), ", %.1f/s", rate);
  } else {
    const double left = (total - done) / rate;
    // Whole seconds under ten minutes; minutes beyond, where seconds would be false precision.
    if (left < 600.0) std::snprintf(text, sizeof(text), ", %.1f/s, %.0f s left", rate, std::ceil(left));
    else std::snprintf(text, sizeof(text), ", %.1f/s, %.0f min left", rate, std::ceil(left / 60.0));
  }
  return text;
}

}  // namespace experiment
}  // namespace visual_collision_learning

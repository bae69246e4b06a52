#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

namespace visual_collision_learning {
namespace experiment {

class ProgressPort;

/// The pace of a phase's loop for its console lines: items per second since the loop started and the time left
/// at that pace. A phase counts what it repeats (probes, commands of a sweep, approaches, goals), so the estimate is
/// about that loop only, never about the phase's other parts.
class ProgressRate {
 public:
  using Clock = std::function<double()>;  ///< seconds on a steady clock

  /// Starts timing now.
  explicit ProgressRate(Clock clock = steadySeconds);
  /// On the clock of the port the lines go to.
  explicit ProgressRate(const ProgressPort& port);

  /// ", 2.1/s, 50 s left" after `done` of `total`; empty before the first item or once nothing is left to
  /// estimate (done >= total gives the rate alone).
  std::string suffix(std::uint32_t done, std::uint32_t total) const;

  static double steadySeconds();

 private:
  Clock clock_;
  double start_s_;
};

}  // namespace experiment
}  // namespace visual_collision_learning

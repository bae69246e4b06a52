#pragma once

#include "visual_collision_learning/evaluation/command_observation.h"
#include "visual_collision_learning/evaluation/error_statistics.h"
#include "visual_collision_learning/jacobian/jacobian_grid.h"

#include <cstdint>
#include <map>
#include <set>

namespace visual_collision_learning {
namespace evaluation {

/// The chained probes' prediction errors.
struct SequentialErrors {
  int commands = 0;  ///< sequence probes the driver sent
  int used = 0;      ///< probes k with an error: k has a usable predecessor (the first probe never has one)
  ErrorSummary rel;  ///< of |x^(k) - x(k)| / |J(q) dq| over the used probes
};

/// `jacobian.sequential`: the grid predicting where the body goes over a chained sequence of small relative
/// commands (driver phase "jacobian_sequence", consecutive in command-id order), each from where the previous
/// one left it:
/// \f[ \hat{\bf x}(k) = {\bf x}(k-1) + J({\bf q}_{before}(k))\, \Delta{\bf q}(k), \qquad
///     e(k) = \frac{\|\hat{\bf x}(k) - {\bf x}(k)\|}{\|J({\bf q}_{before}(k))\, \Delta{\bf q}(k)\|} \f]
/// with x the observed body positions [px], \f$ \Delta q = q_{after} - q_{before} \f$ from the arm's report and J
/// the grid's bilinear JacobianGrid::lookup. Probes k-1, k are consecutive in the sorted ids of the sequence's
/// probes; the pair is used when both bodies were found, the chain is unbroken (q_after(k-1) within
/// kChainTolerance of q_before(k)), the grid has a valid cell and |J dq| > 0.
class SequentialAccumulator {
 public:
  static constexpr double kChainTolerance = 1e-3;  ///< max |q_after(k-1) - q_before(k)| per joint [rad]

  void addProbe(std::uint32_t id) { probes_.insert(id); }
  /// Any command's observation (probe or not, before or after the probe is labelled); a later one replaces.
  void addObservation(const CommandObservation& observation) { observations_[observation.id] = observation; }

  SequentialErrors evaluate(const jacobian::JacobianGrid& grid) const;

 private:
  std::set<std::uint32_t> probes_;
  std::map<std::uint32_t, CommandObservation> observations_;
};

}  // namespace evaluation
}  // namespace visual_collision_learning

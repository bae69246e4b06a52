#pragma once

#include "visual_collision_learning/evaluation/command_observation.h"
#include "visual_collision_learning/evaluation/error_statistics.h"
#include "visual_collision_learning/jacobian/jacobian_grid.h"

#include <cstdint>
#include <limits>
#include <map>
#include <set>

namespace visual_collision_learning {
namespace evaluation {

/// The held-out probes' prediction errors.
struct HeldOutErrors {
  int planned = 0;     ///< held-out probes the driver sent
  int used = 0;        ///< of which the body was found and J(q) dq could be made
  ErrorSummary rel;    ///< of |J(q) dq - dx_obs| / |dx_obs| over the used probes
  double median_abs_error_px = std::numeric_limits<double>::quiet_NaN();  ///< upper median of |J(q) dq - dx_obs| [px]
};

/// `jacobian.held_out`: the learnt grid predicting commands it never learnt from (driver phase
/// "jacobian_prediction": random postures off the grid nodes, random small displacements).
///
/// For each probe, with q = q_before and dq = q_after - q_before from the arm's report and dx_obs the body's
/// observed displacement, the prediction is \f$ \hat{dx} = J(q)\,dq \f$ with J the grid's bilinear
/// JacobianGrid::lookup. A probe counts against `used` — it is not dropped — when its body was not found (or no
/// observation came), the step lacks q, dx_obs is zero, or the grid has no valid cell.
class HeldOutAccumulator {
 public:
  void addProbe(std::uint32_t id) { probes_.insert(id); }
  /// Any command's observation (probe or not, before or after the probe is labelled); a later one replaces.
  void addObservation(const CommandObservation& observation) { observations_[observation.id] = observation; }

  HeldOutErrors evaluate(const jacobian::JacobianGrid& grid) const;

 private:
  std::set<std::uint32_t> probes_;
  std::map<std::uint32_t, CommandObservation> observations_;
};

}  // namespace evaluation
}  // namespace visual_collision_learning

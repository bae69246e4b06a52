#include "visual_collision_learning/evaluation/held_out_accumulator.h"

#include <vector>

namespace visual_collision_learning {
namespace evaluation {

HeldOutErrors HeldOutAccumulator::evaluate(const jacobian::JacobianGrid& grid) const {
  HeldOutErrors out;
  std::vector<double> rel, abs;
  for (std::uint32_t id : probes_) {
    ++out.planned;
    const auto it = observations_.find(id);
    if (it == observations_.end()) continue;
    const CommandObservation& o = it->second;
    const Eigen::Vector2d& observed = o.body_displacement_px;
    if (!o.body_found || !observed.allFinite() || !(observed.norm() > 1e-9) || !o.q_before.allFinite() ||
        !o.q_after.allFinite()) {
      continue;
    }
    const jacobian::JacobianLookup lookup = grid.lookup(o.q_before);
    if (!lookup.valid) continue;
    const double error = (lookup.J * (o.q_after - o.q_before) - observed).norm();
    ++out.used;
    abs.push_back(error);
    rel.push_back(error / observed.norm());
  }
  out.rel = summarize(rel);
  out.median_abs_error_px = upperMedian(abs);
  return out;
}

}  // namespace evaluation
}  // namespace visual_collision_learning

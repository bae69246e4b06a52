#include "visual_collision_learning/evaluation/sequential_accumulator.h"

#include <vector>

namespace visual_collision_learning {
namespace evaluation {
namespace {

const CommandObservation* usable(const std::map<std::uint32_t, CommandObservation>& observations, std::uint32_t id) {
  const auto it = observations.find(id);
  if (it == observations.end()) return nullptr;
  const CommandObservation& o = it->second;
  const bool ok = o.body_found && o.body_px.allFinite() && o.q_before.allFinite() && o.q_after.allFinite();
  return ok ? &o : nullptr;
}

}  // namespace

SequentialErrors SequentialAccumulator::evaluate(const jacobian::JacobianGrid& grid) const {
  SequentialErrors out;
  out.commands = static_cast<int>(probes_.size());
  std::vector<double> rel;
  const CommandObservation* previous = nullptr;
  for (std::uint32_t id : probes_) {
    const CommandObservation* current = usable(observations_, id);
    if (previous && current && (previous->q_after - current->q_before).cwiseAbs().maxCoeff() <= kChainTolerance) {
      const jacobian::JacobianLookup lookup = grid.lookup(current->q_before);
      const Eigen::Vector2d motion = lookup.J * (current->q_after - current->q_before);
      if (lookup.valid && motion.norm() > 1e-9) {
        rel.push_back((previous->body_px + motion - current->body_px).norm() / motion.norm());
      }
    }
    previous = current;
  }
  out.used = static_cast<int>(rel.size());
  out.rel = summarize(rel);
  return out;
}

}  // namespace evaluation
}  // namespace visual_collision_learning

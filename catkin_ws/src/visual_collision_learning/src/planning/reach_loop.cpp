#include "visual_collision_learning/planning/reach_loop.h"

#include "visual_collision_learning/planning/config_error.h"

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <vector>

namespace visual_collision_learning {
namespace planning {

void ReachConfig::validate() const {
  const std::string p = "planning.reach.";
  if (!(goal_threshold_px >= 0 && std::isfinite(goal_threshold_px))) {
    throw ConfigError(p + "goal_threshold_px", mustBe(">= 0 px (0: half a cell)", goal_threshold_px));
  }
  if (max_steps < 1 || max_steps > 100000) throw ConfigError(p + "max_steps", mustBe("in [1, 100000]", max_steps));
  if (max_misses < 1 || max_misses > 1000) throw ConfigError(p + "max_misses", mustBe("in [1, 1000]", max_misses));
  if (!(still_px > 0 && still_px < 100)) throw ConfigError(p + "still_px", mustBe("in (0, 100) px", still_px));
  controller.validate();
}

ReachResult reach(GridPlanner& planner, const jacobian::JacobianGrid& jacobians, ReachArm& arm,
                  const ReachObservation& start, const Eigen::Vector2d& target_px, const ReachConfig& config,
                  const std::function<void(const ReachFeedback&)>& feedback,
                  const std::function<bool()>& cancelled) {
  config.validate();
  ReachResult r;
  const ImageGrid& grid = planner.grid();
  const std::optional<int> goal = grid.cellOf(target_px);
  if (!goal) {
    r.reason = "the target is outside the planner's grid";
    return r;
  }
  if (!start.found) {
    r.reason = "no body position to start from";
    return r;
  }
  const double threshold = config.goal_threshold_px > 0 ? config.goal_threshold_px : 0.5 * grid.cellSize().minCoeff();
  planner.setTarget(*goal);
  planner.solve();
  // A miss says the controller could not make a transition from where the body was in its cell, not that an
  // obstacle stands there: those switches last for this goal only, or a cell near a joint limit or the box
  // collects them goal after goal until no way seems left.
  struct SoftSwitches {
    GridPlanner& planner;
    std::vector<std::pair<int, Action>> switched;
    ~SoftSwitches() {
      for (const auto& [c, a] : switched) planner.unblock(c, a);
    }
  } soft{planner, {}};
  std::vector<int> misses(static_cast<std::size_t>(grid.cellCount() * kActionCount), 0);
  std::vector<std::pair<int, Action>> earlier = planner.blockedTransitions();  // learnt by earlier goals
  int stalls = 0;  // commands in a row that left the body where it was
  ReachObservation now = start;
  r.path.push_back(now.body_px);
  while (true) {
    if ((now.body_px - target_px).norm() <= threshold) {
      r.success = true;
      return r;
    }
    const std::optional<int> cell = grid.cellOf(now.body_px);
    if (!cell) {
      r.reason = "the body left the planner's grid";
      return r;
    }
    if (feedback) feedback({r.steps, now.body_px, planner.value(*cell)});
    if (cancelled && cancelled()) {
      r.reason = "preempted after " + std::to_string(r.steps) + " steps";
      return r;
    }
    if (r.steps >= config.max_steps) {
      r.reason = "not reached within " + std::to_string(config.max_steps) + " steps";
      return r;
    }
    // The step goes to the next cell's centre, or to the target itself in or into the target's cell: aiming at
    // the centre there would cost one more step for nothing.
    std::optional<Action> action = planner.greedy(*cell);
    if (!action && *cell != *goal && !earlier.empty()) {
      // What earlier goals learnt leaves no way: a cell is blocked as a whole though its contact was at one side
      // of it. Forget that once and learn again on the way; what is met again is switched again.
      for (const auto& [c, a] : earlier) planner.unblock(c, a);
      earlier.clear();
      ++r.forgotten;
      planner.solve();
      action = planner.greedy(*cell);
    }
    if (!action && *cell != *goal) {
      r.reason = "the target cannot be reached: every way there is blocked";
      return r;
    }
    const std::optional<int> next_cell = action ? neighbour(grid, *cell, *action) : std::nullopt;
    const Eigen::Vector2d to = next_cell && *next_cell != *goal ? grid.centre(*next_cell) : target_px;
    const ControlStep step = controlStep(jacobians, now.q, now.body_px, to, config.controller);
    if (!step.ok) {
      r.reason = step.reason;
      return r;
    }
    ReachObservation next;
    try {
      next = arm.move(step.dq);
    } catch (const std::exception& e) {
      r.reason = std::string("the arm: ") + e.what();
      return r;
    }
    ++r.steps;
    if (!next.found) {
      r.reason = "the body was not observed after command " + std::to_string(r.steps);
      return r;
    }
    // A blocked transition: switch it to the static model (Eq. 6) and plan again. One that keeps making no progress
    // is switched too, or a cycle of them (a joint limit the arm slides along) would run to max_steps.
    const std::optional<int> landed = grid.cellOf(next.body_px);
    stalls = (next.body_px - now.body_px).norm() < config.still_px ? stalls + 1 : 0;
    if (action && next.blocked && landed == cell) {
      if (planner.block(*cell, *action)) planner.solve();
      ++r.blocked;
      stalls = 0;
    } else if (action && ((landed && landed != cell && planner.value(*landed) <= planner.value(*cell) &&
                           ++misses[static_cast<std::size_t>(*cell * kActionCount + static_cast<int>(*action))] >=
                               config.max_misses) ||
                          stalls >= config.max_misses)) {
      if (planner.block(*cell, *action)) {
        soft.switched.emplace_back(*cell, *action);
        planner.solve();
      }
      ++r.missed;
      stalls = 0;
    } else if (!action && stalls >= config.max_misses) {
      now = next;
      r.path.push_back(now.body_px);
      r.reason = "stalled in the target's cell: " + std::to_string(stalls) + " commands in a row did not move the body";
      return r;
    }
    now = next;
    r.path.push_back(now.body_px);
  }
}

std::optional<int> freeGridSteps(const ImageGrid& grid, const Eigen::Vector2d& from_px, const Eigen::Vector2d& to_px) {
  const std::optional<int> a = grid.cellOf(from_px), b = grid.cellOf(to_px);
  if (!a || !b) return std::nullopt;
  return std::abs(*a % grid.m1 - *b % grid.m1) + std::abs(*a / grid.m1 - *b / grid.m1);
}

}  // namespace planning
}  // namespace visual_collision_learning

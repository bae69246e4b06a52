#include "visual_collision_learning/planning/reach_loop.h"

#include "visual_collision_learning/planning/config_error.h"

#include <cmath>
#include <stdexcept>

namespace visual_collision_learning {
namespace planning {

void ReachConfig::validate() const {
  const std::string p = "planning.reach.";
  if (!(goal_threshold_px >= 0 && std::isfinite(goal_threshold_px))) {
    throw ConfigError(p + "goal_threshold_px", mustBe(">= 0 px (0: half a cell)", goal_threshold_px));
  }
  if (max_steps < 1 || max_steps > 100000) throw ConfigError(p + "max_steps", mustBe("in [1, 100000]", max_steps));
  controller.validate();
}

ReachResult reach(GridPlanner& planner, const jacobian::JacobianGrid& jacobians, ReachArm& arm,
                  const ReachObservation& start, const Eigen::Vector2d& target_px, const ReachConfig& config,
                  const std::function<void(const ReachFeedback&)>& feedback) {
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
    if (r.steps >= config.max_steps) {
      r.reason = "not reached within " + std::to_string(config.max_steps) + " steps";
      return r;
    }
    // In the target's cell the last step goes to the target itself.
    std::optional<Action> action = planner.greedy(*cell);
    if (!action && *cell != *goal) {
      r.reason = "the target cannot be reached: every way there is blocked";
      return r;
    }
    const Eigen::Vector2d to = action ? grid.centre(*neighbour(grid, *cell, *action)) : target_px;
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
    // A blocked transition: switch it to the static model (Eq. 6) and plan again.
    if (action && next.blocked && grid.cellOf(next.body_px) == cell) {
      if (planner.block(*cell, *action)) planner.solve();
      ++r.blocked;
    }
    now = next;
    r.path.push_back(now.body_px);
  }
}

}  // namespace planning
}  // namespace visual_collision_learning

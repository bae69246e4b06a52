#pragma once

#include "visual_collision_learning/jacobian/jacobian_grid.h"
#include "visual_collision_learning/planning/grid_planner.h"
#include "visual_collision_learning/planning/image_controller.h"

#include <Eigen/Core>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace visual_collision_learning {
namespace planning {

/// What the arm and the learners report after one command: the tracked body and whether the static model (Eq. 6)
/// took over or collision-relevant features were seen.
struct ReachObservation {
  bool found = false;                                ///< the body was observed
  Eigen::Vector2d body_px = Eigen::Vector2d::Zero();  ///< [px]
  Eigen::Vector2d q = Eigen::Vector2d::Zero();        ///< joint reading [rad]
  bool blocked = false;  ///< the static model became responsible, or collision-relevant features were recognised
};

/// The arm as the reach loop drives it: one RELATIVE command, then what was seen after it.
class ReachArm {
 public:
  virtual ~ReachArm() = default;
  /// @throws std::runtime_error when the arm or its observation does not answer (the loop ends with the reason).
  virtual ReachObservation move(const Eigen::Vector2d& dq) = 0;
};

struct ReachConfig {
  double goal_threshold_px = 0.0;  ///< reached within this of the target [px]; 0: half the smaller cell side
  int max_steps = 200;             ///< in [1, 100000]
  /// A transition whose command this many times took the body to another cell of no higher value (not the planned
  /// neighbour: a slow step that stays in its cell is no miss) is switched to the static model
  /// as well (the arm cannot make it as planned, e.g. at a joint limit: it slides instead of stopping), so that no
  /// cycle of such moves runs to max_steps; in [1, 1000].
  int max_misses = 3;
  /// A command that moved the body less than this is a stall [px], > 0: max_misses of them in a row switch the
  /// transition tried even when nothing said blocked, and in the target's cell end the goal.
  double still_px = 1.5;
  ControllerConfig controller;

  /// Throws ConfigError naming the first field out of range ("planning.reach.<field>", "planning.controller.<field>").
  void validate() const;
};

/// One step of the loop, for an action's feedback.
struct ReachFeedback {
  int step = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< body [px]
  double value = 0;                                    ///< V of its cell
};

struct ReachResult {
  bool success = false;
  int steps = 0;                       ///< commands sent
  std::vector<Eigen::Vector2d> path;   ///< body positions, the start first [px]
  int blocked = 0;                     ///< commands after which the transition tried was switched to Eq. 6
  int missed = 0;                      ///< transitions switched after max_misses commands that made no progress
  int forgotten = 0;                   ///< 1 when what earlier goals learnt left no way and was forgotten
  std::string reason;                  ///< why not, on failure
};

/// The paper's reaching with obstacle avoidance (§3.4, Figures 9-10), closed-loop: from the body's cell the greedy
/// action of `planner` gives the neighbour cell; controlStep() turns the step to its centre into dq; after each
/// command the observation gives the new state. When a command leaves the body in its cell and the observation
/// says blocked, that (cell, action) is switched to the static model and value iteration runs again, so the plan
/// goes around; so is one that max_misses times took the body to another cell of no higher value, or that max_misses
/// commands in a row left where it was (still_px). Ends with success within goal_threshold_px of the target, or with a reason: the target or the body
/// outside the grid, no body, an unreachable target, no valid Jacobian, max_steps, the arm's own error, or
/// `cancelled` returning true before a command (an action's preempt).
/// `planner` keeps what was learnt (its blocked transitions) for the next goal; the switches for misses and stalls
/// (max_misses) last for this goal only. When what earlier goals learnt leaves no way to the target, it is forgotten
/// once and the goal goes on (a cell is switched as a whole though its contact was at one side of it); the target is
/// unreachable only by what this goal met.
/// @throws ConfigError when `config` is out of range.
ReachResult reach(GridPlanner& planner, const jacobian::JacobianGrid& jacobians, ReachArm& arm,
                  const ReachObservation& start, const Eigen::Vector2d& target_px, const ReachConfig& config,
                  const std::function<void(const ReachFeedback&)>& feedback = {},
                  const std::function<bool()>& cancelled = {});

/// Steps along the grid from the cell of `from_px` to that of `to_px` in the free grid (the Manhattan distance in
/// cells): the shortest path a goal can take, for its path ratio. std::nullopt when either is outside the grid.
std::optional<int> freeGridSteps(const ImageGrid& grid, const Eigen::Vector2d& from_px, const Eigen::Vector2d& to_px);

}  // namespace planning
}  // namespace visual_collision_learning

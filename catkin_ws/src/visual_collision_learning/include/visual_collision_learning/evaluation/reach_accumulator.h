#pragma once

#include "visual_collision_learning/common/json.h"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace visual_collision_learning {
namespace evaluation {

/// The driver phases whose `reach` goals are scored (ExperimentStatus.phase while the goal ran).
constexpr const char* kReachingPhase = "reaching";    ///< obstacle-free, paper Figure 9
constexpr const char* kAvoidancePhase = "avoidance";  ///< a box in the way, paper Figure 10

/// One finished goal of the `reach` action: the phase running when it ended, its target and its result.
struct ReachGoalInput {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::string phase;
  Eigen::Vector2d target_px{kNaN, kNaN};  ///< left image [px]
  bool success = false;
  std::uint32_t steps = 0;           ///< commands sent
  std::uint32_t shortest_steps = 0;  ///< grid steps of the shortest free path from the start's cell; 0: unknown
  std::uint32_t blocked = 0;         ///< commands after which the planner switched to the static model
  std::uint32_t first_command = 0;   ///< the goal's MotorCommand ids are first_command..last_command; 0: none
  std::uint32_t last_command = 0;
  std::vector<Eigen::Vector2d> path;  ///< body positions, the start first [px]
  std::string reason;                 ///< why not, on failure
};

/// Blocks `reaching` and `avoidance` of metrics.json: the paper's reaching (Figure 9) and obstacle avoidance
/// (Figure 10), scored from the planner's results and the simulator's ground truth.
///
/// The first goal of each phase is its demo (the figure's one start posture and target); the others are its
/// trials. A goal's contacts are its commands, first_command..last_command, whose motion hit an obstacle
/// (GroundTruthState.blocked). Ground truth and results arrive in any order — a result usually comes before the
/// ground truth of its last command — so contacts are counted when a block is written, not when a goal arrives.
class ReachAccumulator {
 public:
  /// Commands that hit an obstacle kept for the goals to come; beyond it the oldest (lowest id) is credited to the
  /// goals already there that cover it and forgotten, so a goal arriving that many hits after its own loses them.
  static constexpr std::size_t kHitCapacity = 1u << 16;
  /// The failures key of a failed goal that gave no reason.
  static constexpr const char* kNoReason = "unspecified";

  /// Ground truth of command `id`: did its motion hit an obstacle. A later report of the same id replaces.
  void addStepTruth(std::uint32_t id, bool hit_obstacle);
  /// A goal of kReachingPhase or kAvoidancePhase; goals of any other phase (a user's own) are not scored.
  void addGoal(const ReachGoalInput& goal);

  /// `phase` had a goal (only kReachingPhase and kAvoidancePhase can).
  bool hasGoals(const std::string& phase) const { return phases_.count(phase) > 0; }
  /// Commands of `goal` whose ground truth so far says they hit an obstacle; 0 when first_command is 0.
  int contacts(const ReachGoalInput& goal) const;

  /// The block of `phase` (an empty object without goals). Trials exclude the demo; rates and means over none are
  /// NaN (written null). The path ratio of a goal is steps / shortest_steps, the commands it took over the
  /// fewest grid steps from its start's cell to its target's; it is defined for a successful goal with
  /// shortest_steps > 0 (null otherwise), and mean_steps and mean_path_ratio are over the successful trials.
  ///  - both phases: trials, successes, success_rate, then for kAvoidancePhase contacts (over the trials),
  ///    mean_contacts (per trial), trials_without_contact; then mean_steps, mean_path_ratio,
  ///    demo {success, steps, shortest_steps, path_ratio, contacts, blocked, reason},
  ///    failures {reason: trials that failed with it} (kNoReason for none given),
  ///    goals [{demo, target_px [x, y], path_px [[x, y], ...], success, steps, shortest_steps, blocked, contacts,
  ///    reason}], the demo first, in arrival order [px].
  Json block(const std::string& phase) const;

 private:
  struct Goal {
    ReachGoalInput input;
    int forgotten_contacts = 0;  ///< hits dropped from hits_ at capacity that lie in this goal's commands
  };
  int contactsOf(const Goal& goal) const { return goal.forgotten_contacts + contacts(goal.input); }

  std::set<std::uint32_t> hits_;  ///< command ids whose motion hit an obstacle
  std::map<std::string, std::vector<Goal>> phases_;
};

}  // namespace evaluation
}  // namespace visual_collision_learning

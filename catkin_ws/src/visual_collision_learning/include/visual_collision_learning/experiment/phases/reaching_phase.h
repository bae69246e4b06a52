#pragma once

#include "visual_collision_learning/experiment/phase.h"
#include "visual_collision_learning/experiment/progress_rate.h"

#include <Eigen/Core>

#include <optional>
#include <random>
#include <string>
#include <utility>

namespace visual_collision_learning {
namespace experiment {

/// Paper §3.4, §4.4 and Figure 9: reaching in the obstacle-free workspace through the planner's `reach` action
/// (GridPlanner: value iteration on an image grid, dq = J(q)^+ dx per step). A goal's target is a pixel: the tracked
/// body observed at a target posture (ABSOLUTE move there); then the arm goes ABSOLUTE to the start posture and the
/// goal is sent.
///
/// First the demo, from `demo_start` to `demo_target`: the evaluator takes the first goal of a phase as its demo
/// (the paper's figure), so it is always sent first. Then `trials` seeded trials: a random target posture, then a random start posture, each `margin` of every joint's range
/// inside its limits, at least `min_separation` apart. The margin matters because the planner's grid spans the body
/// positions seen while learning over the joint range: a target at a limit falls on the grid's border.
///
/// Progress: one report per goal, probe_id 0 (the evaluator scores the goals from the action's results, not from
/// probes), and one console line per goal. A goal that fails is an outcome; a PortError (no planner answering, no
/// tracked body) ends the phase.
class ReachingPhase : public Phase {
 public:
  /// Draws of a posture pair closer than min_separation before the phase gives up with a ConfigError.
  static constexpr int kMaxDraws = 10000;
  /// Target postures in a row without a tracked body before the phase gives up with a PortError.
  static constexpr int kMaxMissingBodies = 5;

  /// The goals' settings; avoidance reads the same keys (readReachingConfig).
  struct Config {
    Eigen::Vector2d demo_start = Eigen::Vector2d::Zero();   ///< fractions of each joint's range, in [0, 1]
    Eigen::Vector2d demo_target = Eigen::Vector2d::Zero();  ///< fractions of each joint's range, in [0, 1]
    int trials = 0;              ///< seeded trials after the demo, in [0, 10000]
    double margin = 0;           ///< trial postures keep this fraction of each joint's range from its limits, [0, 0.5)
    double min_separation = 0;   ///< |q_target - q_start| of a trial, at least [rad], in [0, pi)
    int max_steps = 0;           ///< commands per goal at most; 0: the planner's default (reach/max_steps)
    double goal_timeout = 0;     ///< wait for one goal's end [s], > 0
    double body_timeout = 0;     ///< wait for the tracked body at a target posture [s], > 0
  };
  explicit ReachingPhase(const Config& config) : config_(config) {}
  /// @throws PortError without context.reach, when the planner does not answer or the tracked body stays missing;
  /// ConfigError when min_separation does not fit inside the margins.
  void run(PhaseContext& context) override;

 private:
  Config config_;
};

/// Reads demo_start, demo_target, trials, margin, min_separation, max_steps, goal_timeout, body_timeout (all
/// required). @throws ConfigError naming the key.
ReachingPhase::Config readReachingConfig(ConfigSource& config);

/// readReachingConfig, nothing else. @throws ConfigError naming the key.
std::unique_ptr<Phase> makeReachingPhase(ConfigSource& config);

// What reaching and avoidance share.

/// \f[ lo + \frac{u}{2^{32}} (hi - lo) \f] for one integer draw u of `rng`: the same on every machine (the
/// standard distributions are not).
double uniformDraw(std::mt19937& rng, double lo, double hi);

/// @throws ConfigError ("min_separation") when no two postures `margin` inside the limits are min_separation apart.
void checkSeparationFits(const JointLimits& limits, const ReachingPhase::Config& config);

/// A trial's (target, start) postures [rad]: the target drawn first, each uniform within `margin` of every joint's
/// range from the limits, redrawn until they are at least min_separation apart.
/// @throws ConfigError ("min_separation") when that does not fit inside the margins or kMaxDraws draws fail.
std::pair<Eigen::Vector2d, Eigen::Vector2d> drawTrialPostures(std::mt19937& rng, const JointLimits& limits,
                                                              const ReachingPhase::Config& config);

/// Moves the arm ABSOLUTE to `posture` and returns the tracked body there [px]: a goal's target pixel.
/// std::nullopt when the body tracker reports none within timeout_s [s].
std::optional<Eigen::Vector2d> observeTargetPixel(PhaseContext& context, const Eigen::Vector2d& posture,
                                                  double timeout_s);

/// Sends one goal from the arm's present posture through context.reach, then reports it (one more goal done, in
/// `probe_set`, probe_id 0) and writes its console line, "<phase> 3/31: success in 14 steps (shortest 12), 0.2/s,
/// 140 s left" or the reason; `pace` started with the phase's goals. @throws PortError from the port (no planner
/// answering).
ReachOutcome sendReachGoal(PhaseContext& context, Progress& progress, const std::string& probe_set,
                           const Eigen::Vector2d& target_px, const ReachingPhase::Config& config,
                           const ProgressRate& pace);

}  // namespace experiment
}  // namespace visual_collision_learning

#pragma once

#include "visual_collision_learning/experiment/phase.h"
#include "visual_collision_learning/experiment/phases/reaching_phase.h"

#include <Eigen/Core>

namespace visual_collision_learning {
namespace experiment {

/// Paper §3.4, §4.4 and Figure 10: reaching around a box. The box stands beside link 2 at `place` (a touch posture
/// as fractions of the joint range, boxBesideLink2, like collision learning's places; by default place B, never
/// seen while learning). The demo has reaching's demo postures, so that Figures 9 and 10
/// compare; then `trials` seeded trials drawn as reaching's (drawTrialPostures) and kept only
/// when, with the box, start and target are `clearance` from it, the straight joint path between them runs through
/// it for `min_crossing` at least (checked every `line_step`: a graze is nothing to go round), and the target can
/// still be reached from the start through free space (a breadth-first search over a joint grid of `grid_step`,
/// cells free by `path_clearance`).
///
/// That layout uses ground truth (sim::ArmKinematics and sim::CollisionWorld over the scene port's description):
/// the driver may know the scene, the learners never do. Hence the scene port is required; on a real arm a person
/// would place the box, but nothing could check that the trials cross it.
///
/// The target pixels are all observed first, with the workspace clear. The simulator sweeps an ABSOLUTE move along
/// the straight joint path and stops at contact, so the arm cannot jump to a start through the box: before each
/// goal the box is cleared, the arm moves ABSOLUTE to the start, and the box is placed again (simpler than moving
/// along the detour in waypoints, and the box is at the same place for every goal). The workspace is clear at the
/// end. Progress and console lines as reaching's.
class AvoidancePhase : public Phase {
 public:
  /// Drawn posture pairs per trial, on average, before the place is judged to leave no crossing trials.
  static constexpr int kAttemptsPerTrial = 1000;

  struct Config {
    ReachingPhase::Config goals;                         ///< the keys shared with reaching
    double clearance = 0;       ///< start and target at least this far from the box [m], [0, 0.1)
    double path_clearance = 0;  ///< a cell of the detour search is free this far from the box [m], [0, clearance]
    double line_step = 0;       ///< the straight joint path is checked every this [rad], (0, 0.1]
    double min_crossing = 0;    ///< so much of the straight joint path at least runs through the box [rad], (0, 1]
    double grid_step = 0;       ///< the detour search's joint grid [rad], (0, 0.2]
  };
  explicit AvoidancePhase(const Config& config) : config_(config) {}
  /// @throws PortError without context.reach or context.scene, when the planner does not answer or the tracked
  /// body stays missing; ConfigError when a demo posture is not clear of the box or the place leaves too few
  /// crossing trials (kAttemptsPerTrial).
  void run(PhaseContext& context) override;

 private:
  Config config_;
};

/// Reads reaching's keys (readReachingConfig) and clearance, path_clearance, line_step, min_crossing, grid_step
/// (all required). The box is the scene's test box at its place B (scene.test_box), as collision_learning's. @throws ConfigError naming the key.
std::unique_ptr<Phase> makeAvoidancePhase(ConfigSource& config);

}  // namespace experiment
}  // namespace visual_collision_learning

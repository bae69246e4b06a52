#pragma once

#include "visual_collision_learning/experiment/phase.h"

#include <Eigen/Core>

namespace visual_collision_learning {
namespace experiment {

/// Paper §3.2, §4.2: at every node of the estimator's joint grid, the four tests ±dq1, ±dq2 (each from the
/// node, jacobian::nodeTestDisplacements), labelled "jacobian_learning", chained into a tour of the grid unless
/// configured otherwise (makeJacobianSweep). Then, never learned from:
/// `held_out` random postures with one small random command each ("jacobian_prediction"), and a chained
/// sequence of `sequence` small random commands from one random posture ("jacobian_sequence"), the way the
/// planner will use the Jacobian (x(t) + J dq against the next observed body).
class JacobianLearningPhase : public Phase {
 public:
  /// This many probes in a row without the learners' body end the phase with a PortError saying why.
  static constexpr int kMaxMissingBodies = 5;

  struct Config {
    Eigen::Vector2d dq = Eigen::Vector2d::Zero();    ///< test sizes on q1, q2 [rad], each in (0, 0.5)
    bool chained = true;                             ///< the tests as a tour (makeJacobianSweep), not one by one
    int held_out = 0;                                ///< held-out commands, in [0, 10000]
    int sequence = 0;                                ///< chained commands, in [0, 10000]
    double min_step = 0, max_step = 0;               ///< |dq| of held-out and sequence commands [rad]
    double body_timeout = 0;                         ///< [s], > 0
    double grid_timeout = 0;                         ///< wait for the estimator's grid [s], > 0
  };
  explicit JacobianLearningPhase(const Config& config) : config_(config) {}
  void run(PhaseContext& context) override;

 private:
  Config config_;
};

/// Reads dq, chained, held_out, sequence, held_out_step ([min, max] rad), body_timeout, grid_timeout (all required).
/// @throws ConfigError naming the key.
std::unique_ptr<Phase> makeJacobianLearningPhase(ConfigSource& config);

/// The chained sequence: `count` relative commands from `start`, each of random direction and length in
/// [min_step, max_step], a component reflected when it would leave [q_min, q_max]. Seeded like
/// makeBodyAcquisitionPlan (std::mt19937, integer draws): same seed, same sequence on every machine.
std::vector<Eigen::Vector2d> makeCommandSequence(const Eigen::Vector2d& start, const JointLimits& limits, int count,
                                                 double min_step, double max_step, std::uint32_t seed);

}  // namespace experiment
}  // namespace visual_collision_learning

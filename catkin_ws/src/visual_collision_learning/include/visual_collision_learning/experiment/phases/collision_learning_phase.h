#pragma once

#include "visual_collision_learning/experiment/missing_observations.h"
#include "visual_collision_learning/experiment/observation_window.h"
#include "visual_collision_learning/experiment/phase.h"

#include <Eigen/Core>

#include <random>

namespace visual_collision_learning {
namespace experiment {

/// Paper §3.3, §4.3 and Table 1. A box stands beside link 2 at place A; in `episodes` approaches the arm
/// starts backed off from it and pushes towards it in small random commands until the joints stop short
/// (the driver may read joint readings; the learner decides from vision alone), with the learner
/// memorising ("collision_learning"). Then, recognition only, a test set at A ("collision_test_a") and the
/// same at place B, never seen while learning ("collision_test_b"): `test_approaches` approaches that end
/// in contact, then postures near the box, up to `test_images` images per place.
///
/// The box, its places A and B (postures given as fractions of the arm's joint range: the box touches link 2
/// there, so that every arm gets sensible places) and its size are the scene's (scene.test_box); the scene port
/// turns them into box poses. Without a scene (a real arm) the defaults of sim::TestBoxConfig give the places.
class CollisionLearningPhase : public Phase {
 public:
  /// This many commands in a row without the learner's verdict end the phase with a PortError: the learner is gone.
  static constexpr int kMaxMissingVerdicts = 5;
  struct Config {
    int episodes = 0;             ///< learning approaches
    Eigen::Vector2d back_off = Eigen::Vector2d::Zero();  ///< [min, max] q2 back-off of an approach's start [rad]
    double spread = 0;            ///< q1 of an approach's start: touch posture +- spread [rad]
    Eigen::Vector2d push = Eigen::Vector2d::Zero();      ///< [min, max] q2 step of a push [rad]
    double push_q1 = 0;           ///< q1 of a push: +- this [rad]
    int max_pushes = 0;           ///< per approach
    int test_images = 0;          ///< per place
    int test_approaches = 0;      ///< per place
    Eigen::Vector2d near = Eigen::Vector2d::Zero();      ///< [min, max] q2 back-off of a near test posture [rad]
    double timeout = 0;           ///< wait for the learner's verdict on a command [s]
  };
  explicit CollisionLearningPhase(const Config& config) : config_(config) {}
  void run(PhaseContext& context) override;

 private:
  /// One approach from a backed-off start; returns the images it made (commands sent).
  int approach(PhaseContext& context, const Eigen::Vector2d& touch, const std::string& set, bool push_again);
  /// Sends a command: at once while learning (closed loop), through the window in a test set.
  ArmStep send(PhaseContext& context, const Eigen::Vector2d& q, ArmPort::Mode mode);
  /// Waits for the learner's verdict on `step`, at once or when the test set's window says.
  void observe(PhaseContext& context, const ArmStep& step, const std::string& set);
  void testSet(PhaseContext& context, const Eigen::Vector2d& touch, const std::string& set);
  void place(PhaseContext& context, const Eigen::Vector2d& touch, const std::string& name);
  Eigen::Vector2d clampToLimits(const Eigen::Vector2d& q) const;
  double uniform(double lo, double hi);

  Config config_;
  JointLimits limits_;
  std::mt19937 rng_;
  Progress progress_;
  /// The test sets are open loop: commands go ahead of the learner's verdicts (nullptr while learning).
  std::unique_ptr<ObservationWindow> window_;
  std::unique_ptr<MissingObservations> missing_;
};

/// Reads every Config field (all required; names as the fields). @throws ConfigError naming the key.
std::unique_ptr<Phase> makeCollisionLearningPhase(ConfigSource& config);

}  // namespace experiment
}  // namespace visual_collision_learning

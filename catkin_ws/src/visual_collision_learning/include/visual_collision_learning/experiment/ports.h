#pragma once

#include "visual_collision_learning/jacobian/jacobian_grid_spec.h"
#include "visual_collision_learning/sim/scene_config.h"

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace visual_collision_learning {
namespace experiment {

/// A port could not do what a phase asked (no answer within its timeout, shutdown, a refused request).
/// what() says what was waited for or asked, and for how long.
class PortError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The arm's joint limits [rad]: the scene's for the simulator, the arm's own on a real arm.
struct JointLimits {
  Eigen::Vector2d q_min = Eigen::Vector2d::Zero();
  Eigen::Vector2d q_max = Eigen::Vector2d::Zero();
};

/// The arm's answer to one command: what a real arm's driver can report (arm/step). No obstacle and no
/// link: contact is ground truth and is not part of it.
struct ArmStep {
  std::uint32_t id = 0;
  bool accepted = false;  ///< false: refused (NaN, arity, unknown mode) and nothing moved
  bool clamped = false;   ///< the target was clamped to the joint limits
  std::string reason;     ///< why refused or what was clamped; for people, never for decisions
  Eigen::Vector2d q_before = Eigen::Vector2d::Zero();      ///< joint readings [rad]
  Eigen::Vector2d q_after = Eigen::Vector2d::Zero();       ///< joint readings [rad]
  Eigen::Vector2d dq_commanded = Eigen::Vector2d::Zero();  ///< after clamping [rad]
};

/// Sends motor commands and waits for their answers.
class ArmPort {
 public:
  enum class Mode { kRelative, kAbsolute };
  virtual ~ArmPort() = default;
  /// Sends `q` (a displacement for kRelative, a posture for kAbsolute) [rad] and returns its answer.
  /// @throws PortError when no answer comes within the port's timeout, or on shutdown.
  virtual ArmStep move(const Eigen::Vector2d& q, Mode mode) = 0;
  virtual JointLimits jointLimits() const = 0;
};

/// The body detector's observation of one command (the `body` topic).
struct BodySighting {
  std::uint32_t id = 0;
  bool found = false;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< [px], left image
  std::string reason;                                   ///< why not found
};

/// The collision learner's verdict on one command (collision_state).
struct CollisionSighting {
  std::uint32_t id = 0;
  std::uint32_t responsible_model = 0;  ///< 0: the Jacobian model (Eq. 5); 1: the static one (Eq. 6), once created
  bool collision = false;               ///< the default recogniser saw collision-relevant features in the image
  std::uint32_t memorised = 0;          ///< features memorised from this transition
};

/// What the learners make of the commands.
class PerceptionPort {
 public:
  virtual ~PerceptionPort() = default;
  /// The motion cluster (paper Eq. 1-2, `body`) of command `command_id`; std::nullopt when none arrives within
  /// timeout_s [s].
  virtual std::optional<BodySighting> body(std::uint32_t command_id, double timeout_s) = 0;
  /// The body the learners follow for command `command_id` (`body/tracked`, the tracked reference point, unless
  /// configured otherwise); a phase that feeds a learner waits for this one. std::nullopt when none arrives in time.
  virtual std::optional<BodySighting> trackedBody(std::uint32_t command_id, double timeout_s) = 0;
  /// The joint-space grid the Jacobian estimator learns (its n1 x n2 and joint range), so that the sweep
  /// visits exactly its nodes. @throws PortError when the estimator does not announce it within timeout_s.
  virtual jacobian::JacobianGridSpec jacobianGrid(double timeout_s) = 0;
  /// The collision learner's verdict on command `command_id`; std::nullopt when none arrives in time.
  virtual std::optional<CollisionSighting> collision(std::uint32_t command_id, double timeout_s) = 0;
  /// Lets the collision learner memorise features (learning) or only recognise them (test sets).
  /// @throws PortError when the learner does not answer.
  virtual void setCollisionLearning(bool enabled) = 0;
};

/// A box obstacle in the world frame (REP 103: metres, radians).
struct ObstaclePlacement {
  std::string name;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< box centre [m]
  double yaw = 0.0;                                    ///< about world z [rad]
  Eigen::Vector3d size = Eigen::Vector3d::Zero();      ///< edge lengths [m]
};

/// Places or clears obstacles. Absent on a real arm (a person does it when the driver asks).
class ScenePort {
 public:
  virtual ~ScenePort() = default;
  /// The simulated scene, so that a phase can lay out obstacles relative to the arm. Never given to a learner.
  virtual const sim::SceneConfig& description() const = 0;
  /// Replaces the obstacles. @throws PortError with the scene's reason when it refuses.
  virtual void setObstacles(const std::vector<ObstaclePlacement>& obstacles) = 0;
};

/// Where a phase stands, for the console, experiment/status and the evaluator.
struct Progress {
  std::string phase;           ///< the phase running
  std::string probe_set;       ///< the set the probe belongs to (e.g. jacobian_prediction); the evaluator scores by it
  std::uint32_t index = 0;     ///< probes done in the phase
  std::uint32_t total = 0;     ///< probes planned in the phase
  std::uint32_t probe_id = 0;  ///< command id of the probe just done, 0 for none
  bool phase_done = false;
};

class ProgressPort {
 public:
  virtual ~ProgressPort() = default;
  virtual void report(const Progress& progress) = 0;
  /// One console line for people.
  virtual void info(const std::string& line) = 0;
  virtual void warn(const std::string& line) = 0;
  /// Seconds on a steady clock, for the pace in the console lines (ProgressRate); a test's port may stop it.
  virtual double seconds() const;
};

/// One goal of the planner's `reach` action, as it ended.
struct ReachOutcome {
  bool success = false;
  std::uint32_t steps = 0;                 ///< commands sent
  std::vector<Eigen::Vector2d> path;       ///< body positions, the start first [px]
  std::uint32_t blocked = 0;               ///< commands after which the static model was responsible
  std::string reason;                      ///< why not, on failure
  std::uint32_t shortest_steps = 0;        ///< grid steps from the start's cell to the target's, free grid
};

/// The planner (GridPlanner, `reach`): brings the tracked body to a pixel of the left image.
class ReachPort {
 public:
  virtual ~ReachPort() = default;
  /// Sends the goal and waits for its end; a failure of the goal is an outcome, not an exception.
  /// @throws PortError when no planner answers within timeout_s [s], or on shutdown.
  virtual ReachOutcome reach(const Eigen::Vector2d& target_px, std::uint32_t max_steps, double timeout_s) = 0;
};

/// Everything a phase may use. `scene` is nullptr on a real arm; `reach` when no planner runs.
struct PhaseContext {
  ArmPort& arm;
  PerceptionPort& perception;
  ScenePort* scene;
  ProgressPort& progress;
  std::uint32_t seed;
  ReachPort* reach = nullptr;
  /// The open-loop phases send commands ahead of the learners' observations, at most this many unobserved
  /// (ObservationWindow); 1: wait for each, as the closed-loop phases always do.
  std::uint32_t commands_in_flight = 1;
};

}  // namespace experiment
}  // namespace visual_collision_learning

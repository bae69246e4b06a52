#pragma once

#include "visual_collision_learning/common/config_error.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace visual_collision_learning {
namespace arm_interface {

using ::visual_collision_learning::ConfigError;

/// How a real arm behind a joint position controller is driven and judged. Joint vectors follow `joint_names`.
struct ArmInterfaceConfig {
  std::vector<std::string> joint_names;
  std::vector<double> q_min, q_max;  ///< [rad] the joint limits every target is clamped to
  double position_tolerance = 0.005;  ///< [rad] every joint this close to its target: reached
  double still_threshold = 0.002;     ///< [rad] no joint moved more than this ...
  double settle_time = 0.5;           ///< [s] ... for this long: stopped short of the target
  double timeout = 8.0;               ///< [s] neither by then: answered as timed out
  double frame_timeout = 1.0;         ///< [s] after settling, wait this long for a camera image
  /// Throws ConfigError naming the field (joint_names, q_min, ...) and the allowed range.
  void validate() const;
};

/// One MotorCommand as the arm receives it; `mode` is the message's raw value.
struct ArmCommand {
  static constexpr int kRelative = 0;  ///< `q` is a displacement [rad]
  static constexpr int kAbsolute = 1;  ///< `q` is a posture [rad]
  std::uint32_t id = 0;
  int mode = kRelative;
  std::vector<double> q;
};

/// A command's answer: the StepResult's content (msg/StepResult.msg).
struct StepAnswer {
  std::uint32_t id = 0;
  bool accepted = false;
  bool clamped = false;
  std::string reason;  ///< for people: refusal, clamping, stopping short, timing out; empty when reached
  std::vector<double> q_before, q_after, dq_commanded;  ///< [rad]
  std::int64_t settle_stamp_ns = 0;  ///< stamp of the joint reading that ended the motion
};

/// "0.50 s": a duration for a reason text.
std::string secondsText(double seconds);

/// "joint1 0.1000, joint2 -0.2000": a joint vector for a reason text.
std::string jointText(const std::vector<std::string>& names, const std::vector<double>& q);

/// The readings of `joint_names`, in that order, from a JointState's `names` and `positions`. nullopt with `error`
/// set when a joint is missing, the lengths differ or a reading is not finite (a NaN is never passed on).
std::optional<std::vector<double>> orderJoints(const std::vector<std::string>& names,
                                               const std::vector<double>& positions,
                                               const std::vector<std::string>& joint_names, std::string& error);

/// Watches one command at a time: validates and clamps it to a position target, then decides from the joint
/// readings when the motion has ended. Times `now` are seconds on any steady clock.
///  - reached: every joint within position_tolerance of the target;
///  - stopped short: no joint moved more than still_threshold for settle_time (blocked, or a controller that
///    gave up) — reported in `reason` with the remaining distance, as a real arm can;
///  - timed out: neither within `timeout` of the command (expire()).
class MotionMonitor {
 public:
  /// The config must have passed validate().
  explicit MotionMonitor(ArmInterfaceConfig config);

  struct Start {
    bool accepted = false;
    StepAnswer refusal;          ///< when not accepted: the answer, nothing moved
    std::vector<double> target;  ///< when accepted: the posture to command, inside the limits [rad]
  };
  /// Starts watching `command` from the reading `q_now`, stamped `stamp_ns`; a refused command (wrong length,
  /// not finite, unknown mode) is answered at once and nothing is watched.
  Start begin(const ArmCommand& command, const std::vector<double>& q_now, std::int64_t stamp_ns, double now);
  /// A joint reading during the motion: the answer once it has ended, else nullopt. nullopt when idle.
  std::optional<StepAnswer> update(const std::vector<double>& q, std::int64_t stamp_ns, double now);
  /// The timed-out answer once `timeout` has passed since begin(), from the last reading; else nullopt.
  std::optional<StepAnswer> expire(double now);
  bool active() const { return active_; }

 private:
  StepAnswer finish(const std::string& outcome);
  double distanceToTarget(const std::vector<double>& q, std::size_t* worst) const;

  ArmInterfaceConfig config_;
  bool active_ = false;
  StepAnswer answer_;  // filled as the motion goes
  std::vector<double> target_, last_q_, still_q_;
  std::int64_t last_stamp_ns_ = 0;
  double began_ = 0.0, still_since_ = 0.0;
};

}  // namespace arm_interface
}  // namespace visual_collision_learning

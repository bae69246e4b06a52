#pragma once

#include "visual_collision_learning/arm_interface/motion_monitor.h"

#include <algorithm>
#include <deque>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <optional>

namespace visual_collision_learning {
namespace arm_interface {

/// Runs MotorCommands one after the other on a position-controlled arm and pairs each answer with one camera image,
/// so that the learners see what they see with the simulator: one image per command, stamped as its StepResult.
/// A streaming camera gives many images; the one an answer takes is the first stamped at or after the joint reading
/// that ended the motion (and after the previous answer's image). The next command starts only then, so the image
/// shows the arm at rest. With no image within frame_timeout the answer goes out alone, stamped at settle time, and
/// says so (the learners then drop that command).
template <typename Frame>
class StepExecutor {
 public:
  using FramePtr = std::shared_ptr<const Frame>;
  struct Answered {
    StepAnswer step;
    FramePtr frame;            ///< null when no image came in time
    std::int64_t stamp_ns = 0;  ///< the image's stamp, or the settle stamp without one
  };

  /// The config must have passed validate().
  explicit StepExecutor(const ArmInterfaceConfig& config) : config_(config), monitor_(config) {}

  void addCommand(const ArmCommand& command, double now) {
    queue_.push_back({command, now});
    advance(now);
  }
  /// A joint reading in joint_names order (orderJoints()), stamped `stamp_ns`.
  void addJoints(const std::vector<double>& q, std::int64_t stamp_ns, double now) {
    latest_q_ = q;
    latest_stamp_ns_ = stamp_ns;
    if (monitor_.active()) {
      if (auto answer = monitor_.update(q, stamp_ns, now)) await(std::move(*answer), now);
    }
    advance(now);
  }
  void addFrame(std::int64_t stamp_ns, FramePtr frame, double now) {
    if (stamp_ns <= released_stamp_ns_) return;  // older than an image already handed out: never needed
    frames_[stamp_ns] = std::move(frame);
    while (frames_.size() > kMaxFrames) frames_.erase(frames_.begin());
    advance(now);
  }
  /// Timeouts: call it regularly (the arm's readings may stop).
  void tick(double now) {
    if (monitor_.active()) {
      if (auto answer = monitor_.expire(now)) await(std::move(*answer), now);
    }
    advance(now);
  }

  /// Position targets to command, in order, since the last call.
  std::vector<std::vector<double>> takeTargets() { return take(targets_); }
  /// Answers ready since the last call, in command order.
  std::vector<Answered> takeAnswers() { return take(answers_); }
  std::size_t queued() const { return queue_.size(); }

 private:
  static constexpr std::size_t kMaxFrames = 64;
  struct Queued {
    ArmCommand command;
    double received = 0.0;
  };

  template <typename T>
  static std::vector<T> take(std::vector<T>& v) {
    std::vector<T> out;
    out.swap(v);
    return out;
  }

  void await(StepAnswer answer, double now) {
    awaiting_ = std::move(answer);
    awaiting_since_ = now;
  }

  void advance(double now) {
    for (;;) {
      if (awaiting_) {
        if (!release(now)) return;
        continue;
      }
      if (monitor_.active() || queue_.empty()) return;
      const Queued next = queue_.front();
      if (latest_q_.empty()) {
        if (now - next.received < config_.timeout) return;  // no reading yet: the arm's driver may be starting
        queue_.pop_front();
        StepAnswer refused;
        refused.id = next.command.id;
        refused.reason = "no joint readings for " + secondsText(config_.timeout) + ": is the arm's driver publishing joint states?";
        const std::vector<double> unknown(config_.joint_names.size(), std::numeric_limits<double>::quiet_NaN());
        refused.q_before = refused.q_after = refused.dq_commanded = unknown;
        await(std::move(refused), now);
        continue;
      }
      queue_.pop_front();
      MotionMonitor::Start start = monitor_.begin(next.command, latest_q_, latest_stamp_ns_, now);
      if (start.accepted) {
        targets_.push_back(std::move(start.target));
      } else {
        await(std::move(start.refusal), now);
      }
    }
  }

  /// Hands out the awaited answer with its image, or alone once frame_timeout has passed; false: still waiting.
  bool release(double now) {
    const std::int64_t earliest = std::max(awaiting_->settle_stamp_ns, released_stamp_ns_ + 1);
    auto it = frames_.lower_bound(earliest);
    Answered a;
    if (it != frames_.end()) {
      a.frame = it->second;
      a.stamp_ns = it->first;
      released_stamp_ns_ = it->first;
      frames_.erase(frames_.begin(), std::next(it));
    } else if (now - awaiting_since_ >= config_.frame_timeout) {
      a.stamp_ns = std::max(awaiting_->settle_stamp_ns, released_stamp_ns_ + 1);
      released_stamp_ns_ = a.stamp_ns;
      awaiting_->reason += std::string(awaiting_->reason.empty() ? "" : "; ") + "no camera image within " +
                           secondsText(config_.frame_timeout) + " after the motion ended";
    } else {
      return false;
    }
    a.step = std::move(*awaiting_);
    awaiting_.reset();
    // The image shows the arm as read now, not as when the motion ended: a last creep towards the target (or the
    // encoders' noise) would otherwise put q_after a few mrad from the next command's q_before.
    if (!latest_q_.empty() && a.step.q_after.size() == latest_q_.size()) a.step.q_after = latest_q_;
    answers_.push_back(std::move(a));
    return true;
  }

  ArmInterfaceConfig config_;
  MotionMonitor monitor_;
  std::deque<Queued> queue_;
  std::vector<double> latest_q_;
  std::int64_t latest_stamp_ns_ = 0;
  std::optional<StepAnswer> awaiting_;  // ended, waiting for its image
  double awaiting_since_ = 0.0;
  std::map<std::int64_t, FramePtr> frames_;
  std::int64_t released_stamp_ns_ = std::numeric_limits<std::int64_t>::min() + 1;
  std::vector<std::vector<double>> targets_;
  std::vector<Answered> answers_;
};

}  // namespace arm_interface
}  // namespace visual_collision_learning

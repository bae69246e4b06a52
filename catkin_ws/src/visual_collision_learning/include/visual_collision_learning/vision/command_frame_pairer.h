#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace visual_collision_learning {
namespace vision {

/// A motor command's outcome as the pairer needs it (from arm/step; a real arm's driver gives the same).
struct StepInfo {
  std::uint32_t id = 0;
  std::int64_t stamp_ns = 0;  ///< stamp of the command's after image
  bool accepted = true;
  Eigen::Vector2d q_before = Eigen::Vector2d::Zero();      ///< [rad]
  Eigen::Vector2d q_after = Eigen::Vector2d::Zero();       ///< [rad]
  Eigen::Vector2d dq_commanded = Eigen::Vector2d::Zero();  ///< [rad]; differs from q_after - q_before when blocked
};

/// Pairs the frame before and the frame after each command. Frames and steps may arrive in either order, and
/// steps out of order among themselves: they are taken in stamp order (the order the arm carried them out; ids break
/// ties), and a step whose id is not the last one's + 1 waits up to `reorder_wait_ns` (call poll() to let the time
/// count) or until `max_reordered` later steps are pending, for the step before it. The before frame of step k is
/// the after frame of step k-1, used only if the arm did not move in between (q_after of k-1 equals q_before of k
/// within `joint_tolerance`). A step stamped before the last one taken is dropped when it is a late one (an id at
/// most `max_reordered` below) or a duplicate; any other is a new time line (a restarted arm or clock): the chain
/// starts again from it.
template <typename Frame>
class CommandFramePairer {
 public:
  using FramePtr = std::shared_ptr<const Frame>;
  struct Pair {
    StepInfo step;
    FramePtr before, after;
    std::int64_t before_stamp_ns = 0;
  };
  struct Dropped {
    StepInfo step;
    std::string reason;
  };

  using Clock = std::function<std::int64_t()>;  ///< now [ns], monotonic
  static std::int64_t steadyNow() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }

  /// `stamp_tolerance_ns`: the after frame is the first frame stamped in [step, step + tolerance]
  /// (0 for a simulator that stamps both alike; a camera's latency for a real arm).
  CommandFramePairer(std::int64_t stamp_tolerance_ns, double joint_tolerance, std::size_t max_frames = 16,
                     std::int64_t reorder_wait_ns = 500000000, std::size_t max_reordered = 8, Clock clock = steadyNow)
      : stamp_tolerance_ns_(stamp_tolerance_ns),
        joint_tolerance_(joint_tolerance),
        max_frames_(max_frames),
        reorder_wait_ns_(reorder_wait_ns),
        max_reordered_(max_reordered),
        clock_(std::move(clock)) {}

  void addFrame(std::int64_t stamp_ns, FramePtr frame) {
    frames_[stamp_ns] = std::move(frame);
    while (frames_.size() > max_frames_) frames_.erase(frames_.begin());
    resolve();
  }
  void addStep(const StepInfo& step) {
    Pending p{step, clock_()};
    auto at = std::upper_bound(pending_.begin(), pending_.end(), p, [](const Pending& a, const Pending& b) {
      return a.step.stamp_ns < b.step.stamp_ns || (a.step.stamp_ns == b.step.stamp_ns && a.step.id < b.step.id);
    });
    pending_.insert(at, p);
    resolve();
  }
  /// Lets a step that waits for the one before it go once its wait is over (no frame or step may come meanwhile).
  void poll() { resolve(); }
  /// Steps not yet paired or dropped: their frame, or the step before them, is on the way.
  std::size_t pendingSteps() const { return pending_.size(); }

  /// Pairs completed since the last call, in stamp order.
  std::vector<Pair> takePairs() { return take(pairs_); }
  /// Steps that could not be paired, with the reason.
  std::vector<Dropped> takeDropped() { return take(dropped_); }

 private:
  template <typename T>
  static std::vector<T> take(std::vector<T>& v) {
    std::vector<T> out;
    out.swap(v);
    return out;
  }

  void resolve() {
    while (!pending_.empty()) {
      const StepInfo step = pending_.front().step;
      if (have_last_id_ && step.id > last_id_ + 1 && waitForPredecessor()) {
        return;  // the step before it may still come (the topics do not keep steps in order)
      }
      if (have_last_id_ && step.id == last_id_ && step.stamp_ns <= last_stamp_ns_) {
        dropped_.push_back({step, "a duplicate of the command last taken"});
        pending_.pop_front();
        continue;
      }
      if (have_last_id_ && (step.stamp_ns < last_stamp_ns_ || (step.stamp_ns == last_stamp_ns_ && step.id < last_id_))) {
        if (step.id < last_id_ && last_id_ - step.id <= max_reordered_) {
          dropped_.push_back({step, "it came after command " + std::to_string(last_id_) +
                                        ", a later one, was taken (steps out of order beyond the reorder wait)"});
          pending_.pop_front();
          continue;
        }
        // Stamps went back with an unrelated id: the arm (or the clock) restarted. The old time line's frames,
        // stamped after this step, would make it look hopeless; the chain starts again from this step.
        frames_.erase(frames_.upper_bound(step.stamp_ns + stamp_tolerance_ns_), frames_.end());
        have_last_id_ = have_previous_ = false;
      }
      auto it = frames_.lower_bound(step.stamp_ns);
      const bool have = it != frames_.end() && it->first - step.stamp_ns <= stamp_tolerance_ns_;
      if (!have) {
        const bool hopeless = !frames_.empty() && frames_.rbegin()->first > step.stamp_ns + stamp_tolerance_ns_;
        if (!hopeless) return;  // its frame is still on the way
        dropped_.push_back({step, "no image within the stamp tolerance of the step"});
        have_previous_ = false;
        taken();
        continue;
      }
      if (!step.accepted) {
        taken();  // refused: nothing moved; the previous after frame stays the reference
        continue;
      }
      if (!have_previous_) {
        dropped_.push_back({step, "no frame before this command (first command, or the chain broke)"});
      } else if ((previous_.q_after - step.q_before).cwiseAbs().maxCoeff() > joint_tolerance_) {
        dropped_.push_back({step, "the arm moved between the previous command and this one"});
      } else {
        auto before = frames_.find(previous_stamp_ns_);
        if (before == frames_.end()) {
          dropped_.push_back({step, "the before image left the buffer"});
        } else {
          pairs_.push_back({step, before->second, it->second, before->first});
        }
      }
      previous_ = step;
      previous_stamp_ns_ = it->first;
      have_previous_ = true;
      taken();
    }
  }

  /// Whether the front step, whose id leaves a gap, still waits for the step before it.
  bool waitForPredecessor() const {
    if (pending_.size() > max_reordered_) return false;
    const std::uint32_t front = pending_.front().step.id;
    std::int64_t first_arrival = pending_.front().arrived_ns;
    for (const Pending& p : pending_) {
      if (p.step.id > last_id_ && p.step.id < front) return false;  // it is here already, stamped later: take in order
      first_arrival = std::min(first_arrival, p.arrived_ns);
    }
    return clock_() - first_arrival < reorder_wait_ns_;
  }

  void taken() {  // the front step is done with (paired, dropped or refused)
    last_id_ = pending_.front().step.id;
    last_stamp_ns_ = pending_.front().step.stamp_ns;
    have_last_id_ = true;
    pending_.pop_front();
  }

  struct Pending {
    StepInfo step;
    std::int64_t arrived_ns;
  };
  std::int64_t stamp_tolerance_ns_;
  double joint_tolerance_;
  std::size_t max_frames_;
  std::int64_t reorder_wait_ns_;
  std::size_t max_reordered_;
  Clock clock_;
  std::map<std::int64_t, FramePtr> frames_;
  std::deque<Pending> pending_;  // by stamp
  std::uint32_t last_id_ = 0;    // the step last taken (paired, dropped or refused)
  std::int64_t last_stamp_ns_ = 0;
  bool have_last_id_ = false;
  StepInfo previous_;
  std::int64_t previous_stamp_ns_ = 0;
  bool have_previous_ = false;
  std::vector<Pair> pairs_;
  std::vector<Dropped> dropped_;
};

}  // namespace vision
}  // namespace visual_collision_learning

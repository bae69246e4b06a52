#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <deque>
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

/// Pairs the frame before and the frame after each command. Frames and steps may arrive in either order.
/// The before frame of step k is the after frame of step k-1, used only if the arm did not move in between
/// (q_after of k-1 equals q_before of k within `joint_tolerance`).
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

  /// `stamp_tolerance_ns`: the after frame is the first frame stamped in [step, step + tolerance]
  /// (0 for a simulator that stamps both alike; a camera's latency for a real arm).
  CommandFramePairer(std::int64_t stamp_tolerance_ns, double joint_tolerance, std::size_t max_frames = 16)
      : stamp_tolerance_ns_(stamp_tolerance_ns), joint_tolerance_(joint_tolerance), max_frames_(max_frames) {}

  void addFrame(std::int64_t stamp_ns, FramePtr frame) {
    frames_[stamp_ns] = std::move(frame);
    while (frames_.size() > max_frames_) frames_.erase(frames_.begin());
    resolve();
  }
  void addStep(const StepInfo& step) {
    pending_.push_back(step);
    resolve();
  }

  /// Pairs completed since the last call, in step order.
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
      const StepInfo step = pending_.front();
      auto it = frames_.lower_bound(step.stamp_ns);
      const bool have = it != frames_.end() && it->first - step.stamp_ns <= stamp_tolerance_ns_;
      if (!have) {
        const bool hopeless = !frames_.empty() && frames_.rbegin()->first > step.stamp_ns + stamp_tolerance_ns_;
        if (!hopeless) return;  // its frame is still on the way
        dropped_.push_back({step, "no image within the stamp tolerance of the step"});
        have_previous_ = false;
        pending_.pop_front();
        continue;
      }
      if (!step.accepted) {
        pending_.pop_front();  // refused: nothing moved; the previous after frame stays the reference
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
      pending_.pop_front();
    }
  }

  std::int64_t stamp_tolerance_ns_;
  double joint_tolerance_;
  std::size_t max_frames_;
  std::map<std::int64_t, FramePtr> frames_;
  std::deque<StepInfo> pending_;
  StepInfo previous_;
  std::int64_t previous_stamp_ns_ = 0;
  bool have_previous_ = false;
  std::vector<Pair> pairs_;
  std::vector<Dropped> dropped_;
};

}  // namespace vision
}  // namespace visual_collision_learning

#pragma once

#include <cstddef>
#include <deque>
#include <functional>

namespace visual_collision_learning {
namespace experiment {

/// Pipelining for the open-loop parts of a phase (body acquisition, the Jacobian sweep, the collision test sets):
/// their next command does not depend on what the learners make of the last one, so it is sent before the
/// learners have answered, and SIFT, rendering and the learners work on several frames at once. The learners
/// pair steps, frames and features by command id, so nothing is lost or reordered by it; only the wait moves.
///
/// The window counts every command sent (`sent`) and holds the wait for each observed one (`observe`). Before
/// a command would make more than `depth` commands unobserved, the oldest waits run, in send order: an
/// observation of command k also vouches for the commands sent before k (they went through the same queues
/// first). depth 1 is the closed loop: each observed command is waited for before the next is sent.
class ObservationWindow {
 public:
  using Wait = std::function<void()>;

  /// @throws std::invalid_argument when depth is 0.
  explicit ObservationWindow(std::size_t depth);
  /// Pending waits are dropped, not run: a window is left early only when a wait or a command threw.
  ~ObservationWindow() = default;

  /// Call before each command: runs the oldest waits until the command to come leaves at most `depth` unobserved.
  void beforeSend();
  /// A command was sent whose observation nobody waits for by itself (a repositioning move).
  void sent();
  /// A command was sent; `wait` awaits (and reports) its observation. With depth 1 it runs at once.
  void observe(Wait wait);
  /// Runs every pending wait, in send order: before the scene or a learner's mode changes, and at a phase's end.
  void drain();

  std::size_t depth() const { return depth_; }
  /// Commands sent and not yet vouched for by an observation.
  std::size_t unobserved() const { return entries_.size(); }

 private:
  /// Runs waits from the front until at most `keep` commands stay unobserved; moves with no wait after them are let go.
  void settle(std::size_t keep);

  std::size_t depth_;
  std::deque<Wait> entries_;  // one per command sent, empty for those nobody waits for
};

}  // namespace experiment
}  // namespace visual_collision_learning

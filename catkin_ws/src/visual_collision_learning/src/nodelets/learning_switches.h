#pragma once

#include <ros/ros.h>

#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>

namespace visual_collision_learning {

/// The collision learner's learning switches as topics. Live, each switch is published on ~learning with the last
/// command the learner had processed, so a bag keeps when it happened; replaying (offline.launch), the recorded
/// switches (~recorded_learning) are applied before the first later command, exactly where the live run made them,
/// whatever the pace of the re-run.
class LearningSwitches {
 public:
  LearningSwitches(ros::NodeHandle& private_nh, bool replay);

  /// Publishes a switch made now, after command `after_id`.
  void announce(bool learning, std::uint32_t after_id);
  /// Calls `apply` for each recorded switch that comes before command `id`, in order.
  void applyBefore(std::uint32_t id, const std::function<void(bool)>& apply);
  bool replaying() const { return replay_; }

 private:
  struct Switch {
    bool learning;
    std::uint32_t after_id;
  };
  bool replay_;
  ros::Publisher pub_;
  ros::Subscriber recorded_sub_;
  std::mutex mutex_;  // the recorded switches arrive on another callback than the commands
  std::deque<Switch> recorded_;
  std::uint32_t last_id_ = 0;  // the command last asked about: a switch recorded before it came too late
};

}  // namespace visual_collision_learning

#pragma once

// The experiment's ReachPort (experiment/ports.h) over the planner's actionlib action `reach`.
#include "visual_collision_learning/ReachAction.h"
#include "visual_collision_learning/experiment/ports.h"

#include <actionlib/client/simple_action_client.h>
#include <ros/ros.h>

#include <atomic>

namespace visual_collision_learning {

class RosReachPort : public experiment::ReachPort {
 public:
  RosReachPort(ros::NodeHandle& nh, const std::atomic<bool>& stop) : client_(nh, "reach", false), stop_(stop) {}
  /// @throws experiment::PortError when no server answers within 10 s, no result comes within timeout_s (the
  /// goal is cancelled), or on shutdown.
  experiment::ReachOutcome reach(const Eigen::Vector2d& target_px, std::uint32_t max_steps, double timeout_s) override;

 private:
  actionlib::SimpleActionClient<ReachAction> client_;
  const std::atomic<bool>& stop_;
};

}  // namespace visual_collision_learning

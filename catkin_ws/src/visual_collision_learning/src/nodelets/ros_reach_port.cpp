#include "ros_reach_port.h"

#include <cstdio>
#include <string>

namespace visual_collision_learning {

experiment::ReachOutcome RosReachPort::reach(const Eigen::Vector2d& target_px, std::uint32_t max_steps, double timeout_s) {
  char target[80];
  std::snprintf(target, sizeof(target), "(%.1f, %.1f) px", target_px.x(), target_px.y());
  const ros::WallTime server_deadline = ros::WallTime::now() + ros::WallDuration(10.0);
  while (!client_.waitForServer(ros::Duration(0.1))) {  // in slices: a shutdown must not wait for it
    if (stop_ || !ros::ok()) throw experiment::PortError("shutting down");
    if (ros::WallTime::now() > server_deadline) {
      throw experiment::PortError(std::string("no reach action server within 10 s for the goal ") + target +
                                  ": is the GridPlanner running?");
    }
  }
  ReachGoal goal;
  goal.target.x = target_px.x();
  goal.target.y = target_px.y();
  goal.max_steps = max_steps;
  client_.sendGoal(goal);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (!client_.waitForResult(ros::Duration(0.1))) {
    if (stop_ || !ros::ok()) {
      client_.cancelGoal();
      throw experiment::PortError("shutting down");
    }
    if (ros::WallTime::now() > deadline) {
      client_.cancelGoal();
      throw experiment::PortError("no reach result for the goal " + std::string(target) + " within " +
                                  std::to_string(timeout_s) + " s (goal cancelled)");
    }
  }
  const actionlib::SimpleClientGoalState state = client_.getState();
  const ReachResultConstPtr r = client_.getResult();
  experiment::ReachOutcome out;
  if (r) {
    out.success = r->success && state == actionlib::SimpleClientGoalState::SUCCEEDED;
    out.steps = r->steps;
    for (const geometry_msgs::Point& p : r->path) out.path.emplace_back(p.x, p.y);
    out.blocked = r->blocked;
    out.reason = r->reason;
    out.shortest_steps = r->shortest_steps;
  }
  if (!out.success && out.reason.empty()) out.reason = "the goal ended " + state.toString() + ": " + state.getText();
  return out;
}

}  // namespace visual_collision_learning

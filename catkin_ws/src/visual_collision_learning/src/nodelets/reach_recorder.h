#pragma once

// The evaluator's view of the planner's `reach` action: every goal (reach/goal, with the experiment phase running
// when it was sent and the left camera image then) joined with its result (reach/result) into
// evaluation::ReachGoalInput; the camera image of each phase's first goal (its demo, Figures 9-10) is saved as
// figures/<phase>_camera.png for make_report.py to draw on.
#include "visual_collision_learning/ReachAction.h"
#include "visual_collision_learning/evaluation/experiment_metrics.h"

#include <ros/ros.h>
#include <sensor_msgs/Image.h>

#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string>

namespace visual_collision_learning {

class ReachRecorder {
 public:
  /// Every callback runs with `mutex` held (the evaluator's); `phase` gives the phase running now.
  ReachRecorder(ros::NodeHandle& nh, std::mutex& mutex, evaluation::ExperimentMetrics& metrics,
                std::string results_dir, std::function<std::string()> phase);

 private:
  struct Pending {
    std::string phase;
    Eigen::Vector2d target;
  };
  void onGoal(const ReachActionGoal& goal);
  void onResult(const ReachActionResult& result);
  void saveCamera(const std::string& phase);

  std::mutex& mutex_;
  evaluation::ExperimentMetrics& metrics_;
  std::string results_dir_;
  std::function<std::string()> phase_;
  ros::Subscriber goal_sub_, result_sub_, image_sub_;
  sensor_msgs::ImageConstPtr image_;
  std::map<std::string, Pending> pending_;  // by goal id
  std::set<std::string> pictured_;          // phases whose demo image is saved
};

}  // namespace visual_collision_learning

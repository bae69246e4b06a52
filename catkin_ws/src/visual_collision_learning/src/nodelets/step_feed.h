#pragma once

#include "feature_conversions.h"  // toStepInfo
#include "input_checks.h"         // refusingBad

#include <ros/ros.h>

#include <functional>
#include <mutex>
#include <string>

namespace visual_collision_learning {

/// The `arm/step` input of a learner that pairs steps with frames (vision::CommandFramePairer, or
/// collision::StepAssembler around one): steps that pass input_checks.h go to `pairing.addStep` and, because a step
/// that waits for the one before it (out of order in transit) must be let go by time even when nothing else
/// arrives, a steady timer polls the pairing while a step waits. Both feed the pairing and call `progress` under
/// `mutex`. `problem` (optional) is a further check a step must pass (like input_checks.h's, it names what is wrong
/// or says ""); it runs before the lock, so it must read nothing but the step.
template <typename Pairing>
class StepFeed {
 public:
  StepFeed(ros::NodeHandle& nh, const std::string& nodelet_name, std::mutex& mutex, Pairing& pairing,
           std::function<void()> progress, std::function<std::string(const StepResult&)> problem = {})
      : mutex_(mutex), pairing_(pairing), progress_(std::move(progress)), problem_(std::move(problem)) {
    sub_ = nh.subscribe<StepResult>("arm/step", 50, refusingBad<StepResult>(nodelet_name, "arm/step", [this, nodelet_name](const StepResultConstPtr& m) {
      const std::string problem = problem_ ? problem_(*m) : "";
      if (!problem.empty()) {
        ROS_ERROR_THROTTLE_NAMED(1.0, nodelet_name, "%s: arm/step refused: %s", nodelet_name.c_str(), problem.c_str());
        return;
      }
      std::lock_guard<std::mutex> lock(mutex_);
      pairing_.addStep(toStepInfo(*m));
      progress_();
    }));
    poll_timer_ = nh.createSteadyTimer(ros::WallDuration(0.1), [this](const ros::SteadyTimerEvent&) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (pairing_.pendingSteps() == 0) return;
      pairing_.poll();
      progress_();
    });
  }
  StepFeed(const StepFeed&) = delete;
  StepFeed& operator=(const StepFeed&) = delete;

 private:
  std::mutex& mutex_;
  Pairing& pairing_;
  std::function<void()> progress_;
  std::function<std::string(const StepResult&)> problem_;
  ros::Subscriber sub_;
  ros::SteadyTimer poll_timer_;
};

}  // namespace visual_collision_learning

#include "reach_recorder.h"

#include "visual_collision_learning/common/atomic_file.h"

#include <cv_bridge/cv_bridge.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sensor_msgs/image_encodings.h>

#include <sys/stat.h>

namespace visual_collision_learning {

ReachRecorder::ReachRecorder(ros::NodeHandle& nh, std::mutex& mutex, evaluation::ExperimentMetrics& metrics,
                             std::string results_dir, std::function<std::string()> phase)
    : mutex_(mutex), metrics_(metrics), results_dir_(std::move(results_dir)), phase_(std::move(phase)) {
  goal_sub_ = nh.subscribe<ReachActionGoal>("reach/goal", 10, [this](const ReachActionGoalConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    onGoal(*m);
  });
  result_sub_ = nh.subscribe<ReachActionResult>("reach/result", 10, [this](const ReachActionResultConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    onResult(*m);
  });
  image_sub_ = nh.subscribe<sensor_msgs::Image>("stereo/left/image_raw", 1, [this](const sensor_msgs::ImageConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    image_ = m;
  });
}

void ReachRecorder::onGoal(const ReachActionGoal& goal) {
  const std::string phase = phase_();
  pending_[goal.goal_id.id] = {phase, Eigen::Vector2d(goal.goal.target.x, goal.goal.target.y)};
  while (pending_.size() > 100) pending_.erase(pending_.begin());  // results that never came
  if ((phase == evaluation::kReachingPhase || phase == evaluation::kAvoidancePhase) &&
      pictured_.insert(phase).second) {
    saveCamera(phase);
  }
}

void ReachRecorder::onResult(const ReachActionResult& result) {
  const auto it = pending_.find(result.status.goal_id.id);
  if (it == pending_.end()) return;  // sent before the evaluator was up: its phase is unknown
  evaluation::ReachGoalInput in;
  in.phase = it->second.phase;
  in.target_px = it->second.target;
  const ReachResult& r = result.result;
  in.success = r.success;
  in.steps = r.steps;
  in.shortest_steps = r.shortest_steps;
  in.blocked = r.blocked;
  in.first_command = r.first_command;
  in.last_command = r.last_command;
  for (const geometry_msgs::Point& p : r.path) in.path.emplace_back(p.x, p.y);
  in.reason = r.reason.empty() && !r.success ? result.status.text : r.reason;
  pending_.erase(it);
  metrics_.reach().addGoal(in);
}

void ReachRecorder::saveCamera(const std::string& phase) {
  if (!image_) return;
  try {
    cv::Mat bgr;
    cv::cvtColor(cv_bridge::toCvShare(image_, sensor_msgs::image_encodings::RGB8)->image, bgr, cv::COLOR_RGB2BGR);
    std::vector<unsigned char> png;
    cv::imencode(".png", bgr, png);
    ::mkdir((results_dir_ + "/figures").c_str(), 0755);
    writeFileAtomically(results_dir_ + "/figures/" + phase + "_camera.png", std::string(png.begin(), png.end()));
  } catch (const std::exception& e) {
    ROS_ERROR("the %s camera image was not saved: %s", phase.c_str(), e.what());
  }
}

}  // namespace visual_collision_learning

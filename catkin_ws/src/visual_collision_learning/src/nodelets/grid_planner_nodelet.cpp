// The paper's reaching with obstacle avoidance (Sec. 3.4, Figures 9-10) as the actionlib server `reach`: planning::reach
// over the image grid, the learnt Jacobian grid and the tracked body, the blocked transitions it learns saved with the
// models. Reads jacobian_grid, body/tracked, arm/step, collision_state and the left camera: a real arm's topics too.
#include "input_checks.h"
#include "jacobian_conversions.h"
#include "latest_message.h"
#include "planner_conversions.h"

#include "visual_collision_learning/ExperimentStatus.h"
#include "visual_collision_learning/ReachAction.h"

#include <actionlib/server/simple_action_server.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

#include <memory>
#include <mutex>

namespace visual_collision_learning {

class GridPlannerNodelet : public nodelet::Nodelet {
 public:
  ~GridPlannerNodelet() override {
    stop_ = true;
    if (arm_) arm_->wakeAll();
    if (server_) server_->shutdown();
  }

 private:
  void onInit() override;
  void execute(const ReachGoalConstPtr& goal);
  /// The planner for a goal: the one of this run, else one over the positions seen (or given); nullptr and why not.
  planning::GridPlanner* planner(std::string& why);
  /// The grid and the blocked transitions to model_path, if any; a failure is logged, the old file kept.
  void save();
  void publish(const std::vector<Eigen::Vector2d>& path, const Eigen::Vector2d& target, bool done, bool success);

  PlannerParams params_;       // as loaded: RosReachArm and makePlanner read it from other threads, never written after
  PlannerParams live_params_;  // params_ with the live changes, under params_mutex_; a goal takes its reach and gamma
  std::mutex params_mutex_;
  std::unique_ptr<LiveParams<GridPlannerLiveConfig>> live_;
  std::atomic<bool> stop_{false};
  std::unique_ptr<RosReachArm> arm_;
  std::unique_ptr<actionlib::SimpleActionServer<ReachAction>> server_;
  ros::Subscriber grid_sub_, seen_sub_, status_sub_;
  ros::Publisher path_pub_, markers_pub_, debug_pub_;
  std::mutex mutex_;  // guards what the subscriptions write
  std::shared_ptr<const jacobian::JacobianGrid> jacobians_;
  std::vector<Eigen::Vector2d> seen_;  // body positions seen, for the grid's default extent
  std::unique_ptr<LatestMessage<sensor_msgs::Image>> image_;
  std::unique_ptr<LatestMessage<sensor_msgs::CameraInfo>> info_;
  std::mutex plan_mutex_;  // guards making planner_ (the execute thread or the status callback); never reset after
  std::mutex use_mutex_;   // held while a goal uses planner_ and while it is saved
  std::unique_ptr<planning::GridPlanner> planner_;
};

void GridPlannerNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  try {
    ParamReader p = ParamReader::fromNodeHandle(pnh);
    params_ = readPlannerParams(p);
    p.ignore("live");  // LiveParams' own copies
    p.rejectUnknown();
  } catch (const std::exception& e) {
    NODELET_FATAL("invalid parameter %s", e.what());
    throw;
  }
  if (!params_.load_model.empty()) {
    std::string message;
    planner_ = loadPlanner(params_, message);
    if (planner_) NODELET_INFO("%s", message.c_str());
    if (!planner_ && params_.model_path == params_.load_model) params_.model_path.clear();  // never overwrite it
    if (!planner_) NODELET_ERROR("%s; the grid is made over the body positions seen instead%s", message.c_str(),
                                 params_.model_path.empty() ? ", not saved" : "");
  }
  arm_ = std::make_unique<RosReachArm>(nh, params_, stop_);
  live_params_ = params_;
  live_ = livePlannerParams(pnh, [this](const PlannerParams& p) {
    std::lock_guard<std::mutex> lock(params_mutex_);
    live_params_ = p;
  });
  path_pub_ = pnh.advertise<ImagePath>("path", 1, true);
  markers_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  debug_pub_ = pnh.advertise<sensor_msgs::Image>("debug_image", 1);
  grid_sub_ = nh.subscribe<JacobianGrid>("jacobian_grid", 1, refusingBad<JacobianGrid>(getName(), "jacobian_grid", [this](const JacobianGridConstPtr& m) {
    auto grid = std::make_shared<const jacobian::JacobianGrid>(fromMessage(*m));
    std::lock_guard<std::mutex> lock(mutex_);
    jacobians_ = grid;
  }));
  seen_sub_ = nh.subscribe<BodyObservation>("body/tracked", 50, refusingBad<BodyObservation>(getName(), "body/tracked", [this](const BodyObservationConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (m->found && seen_.size() < 1000000) seen_.emplace_back(m->position.x, m->position.y);
  }));
  image_ = std::make_unique<LatestMessage<sensor_msgs::Image>>(nh, "stereo/left/image_raw");
  info_ = std::make_unique<LatestMessage<sensor_msgs::CameraInfo>>(nh, "stereo/left/camera_info");
  status_sub_ = nh.subscribe<ExperimentStatus>("experiment/status", 1000, [this](const ExperimentStatusConstPtr& m) {
    if (m->phase_done && m->phase == params_.learn_phase) {  // learning is over: the grid is made and saved now
      std::string why;
      std::unique_lock<std::mutex> use(use_mutex_, std::try_to_lock);  // else a goal runs and saves at its end
      if (!planner(why)) NODELET_WARN("%s", why.c_str());
      else if (use) save();
    }
  });
  server_ = std::make_unique<actionlib::SimpleActionServer<ReachAction>>(
      nh, "reach", [this](const ReachGoalConstPtr& goal) { execute(goal); }, false);
  server_->start();
  NODELET_INFO("reach action ready (grid %s)", planner_ ? "loaded" : "over the body positions seen, made at the first goal");
}

planning::GridPlanner* GridPlannerNodelet::planner(std::string& why) {
  std::lock_guard<std::mutex> plan_lock(plan_mutex_);
  if (planner_) return planner_.get();
  std::vector<Eigen::Vector2d> seen;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    seen = seen_;
  }
  planner_ = makePlanner(params_, seen, why);
  if (!planner_) return nullptr;
  const planning::ImageGrid& g = planner_->grid();
  NODELET_INFO("planner grid %d x %d over x [%.1f, %.1f], y [%.1f, %.1f] px (%zu body positions seen)", g.m1, g.m2,
               g.x_min, g.x_max, g.y_min, g.y_max, seen.size());
  return planner_.get();
}

void GridPlannerNodelet::execute(const ReachGoalConstPtr& goal) {
  ReachResult result;
  const Eigen::Vector2d target(goal->target.x, goal->target.y);
  std::unique_lock<std::mutex> lock(mutex_);
  const std::shared_ptr<const jacobian::JacobianGrid> jacobians = jacobians_;
  lock.unlock();
  std::lock_guard<std::mutex> use(use_mutex_);
  const std::string bad_goal = problemOf(*goal);  // a bad goal changes nothing: not even a grid is made for it
  planning::GridPlanner* plan = bad_goal.empty() ? planner(result.reason) : nullptr;
  if (!bad_goal.empty()) {
    result.reason = bad_goal;
  } else if (!jacobians) {
    result.reason = "no jacobian_grid yet (is the JacobianEstimator running or a Jacobian model loaded?)";
  } else if (plan) {
    std::unique_lock<std::mutex> params_lock(params_mutex_);
    planning::ReachConfig config = live_params_.reach;
    plan->setConfig(live_params_.value_iteration);  // a live gamma, from this goal on
    params_lock.unlock();
    if (goal->max_steps > 0) config.max_steps = static_cast<int>(std::min<std::uint32_t>(goal->max_steps, 100000));
    try {
      const planning::ReachObservation start = arm_->observeNow();
      result.first_command = arm_->lastCommand() + 1;
      result.shortest_steps = static_cast<std::uint32_t>(planning::freeGridSteps(plan->grid(), start.body_px, target).value_or(0));
      std::vector<Eigen::Vector2d> live;  // the path so far, for planner/path and the pictures
      const planning::ReachResult r = planning::reach(
          *plan, *jacobians, *arm_, start, target, config,
          [&](const planning::ReachFeedback& f) {
            server_->publishFeedback(toFeedbackMessage(f));
            live.push_back(f.position);
            publish(live, target, false, false);
          },
          [&] { return stop_ || !ros::ok() || server_->isPreemptRequested(); });
      toResultMessage(r, result);
      if (r.steps == 0) result.first_command = 0;
      else result.last_command = arm_->lastCommand();
      publish(r.path, target, true, r.success);
    } catch (const std::exception& e) {
      result.success = false;
      result.reason = e.what();
    }
    save();
  }
  if (!result.success) NODELET_WARN("reach (%.1f, %.1f) px: %s", target.x(), target.y(), result.reason.c_str());
  if (server_->isPreemptRequested() && !result.success) server_->setPreempted(result, result.reason);
  else if (result.success) server_->setSucceeded(result);
  else server_->setAborted(result, result.reason);
}

void GridPlannerNodelet::save() {
  if (params_.model_path.empty() || !planner_) return;
  try {
    savePlanner(*planner_, params_.model_path);
  } catch (const std::exception& e) {
    NODELET_ERROR("planner model not saved: %s", e.what());
  }
}

void GridPlannerNodelet::publish(const std::vector<Eigen::Vector2d>& path, const Eigen::Vector2d& target, bool done,
                                 bool success) {
  const sensor_msgs::ImageConstPtr image = image_->get();
  const sensor_msgs::CameraInfoConstPtr info = info_->get();
  path_pub_.publish(ImagePathConstPtr(toPathMessage(path, target, done, success, info ? info->header.frame_id : "")));
  if (info) markers_pub_.publish(visualization_msgs::MarkerArrayConstPtr(plannerMarkers(*planner_, path, target, *info)));
  if (!image || debug_pub_.getNumSubscribers() == 0) return;
  std::string why;  // a picture never ends a goal (a real camera's encoding, say)
  const sensor_msgs::ImageConstPtr out = toDebugImage(*image, *planner_, {path, target, arm_->collisionFeatures()}, why);
  if (out) debug_pub_.publish(out);
  else NODELET_ERROR_THROTTLE(5.0, "no planner/debug_image: %s", why.c_str());
}

}  // namespace visual_collision_learning

PLUGINLIB_EXPORT_CLASS(visual_collision_learning::GridPlannerNodelet, nodelet::Nodelet)

#pragma once

// The GridPlanner nodelet's pieces: its parameters, the arm as the reach loop drives it over ROS topics, and its
// rviz markers.
#include "live_params.h"
#include "param_reader.h"
#include "ros_experiment_ports.h"

#include "visual_collision_learning/GridPlannerLiveConfig.h"
#include "visual_collision_learning/ImagePath.h"
#include "visual_collision_learning/ReachAction.h"
#include "visual_collision_learning/jacobian/jacobian_grid.h"
#include "visual_collision_learning/planning/reach_drawing.h"
#include "visual_collision_learning/planning/reach_loop.h"

#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <visualization_msgs/MarkerArray.h>

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace visual_collision_learning {

struct PlannerParams {
  std::optional<planning::ImageGrid> fixed_grid;  ///< grid/extent given: no grid over the positions seen
  int m1 = 10, m2 = 10;
  double margin_px = 0.0;
  int min_positions = 20;        ///< body positions seen before a grid over them may be made
  planning::ValueIterationConfig value_iteration;
  planning::ReachConfig reach;
  double step_timeout = 10.0;       ///< [s] for arm/step and body/tracked of a command
  double collision_timeout = 2.0;   ///< [s] for collision_state; without one, vision alone says blocked
  std::string model_path, load_model;
  std::string learn_phase = "jacobian_learning";  ///< at its end (experiment/status) the grid is made; "": at the first goal
};

/// The planner's live parameters (cfg/GridPlannerLive.cfg, <planner>/live): on a change, `apply` gets every
/// parameter read again and validated as at load; a refused value is logged and the old ones stay.
std::unique_ptr<LiveParams<GridPlannerLiveConfig>> livePlannerParams(const ros::NodeHandle& private_nh,
                                                                     std::function<void(const PlannerParams&)> apply);

/// Reads and validates every parameter of the planner's private namespace. @throws ParamError or ConfigError
/// naming the parameter.
PlannerParams readPlannerParams(ParamReader& p);

/// The planner of a saved model (params.load_model) with its blocked transitions; nullptr when it cannot be read or
/// is for another grid (planning::gridMismatch with params.m1, m2 and fixed_grid). `message` says what was loaded,
/// or why not.
std::unique_ptr<planning::GridPlanner> loadPlanner(const PlannerParams& params, std::string& message);

/// Its grid and blocked transitions to `path` (planning::savePlannerModel), making the folder first.
/// @throws std::runtime_error naming the file when it cannot be written (the old file stays).
void savePlanner(const planning::GridPlanner& planner, const std::string& path);

/// The planner over the grid given (params.fixed_grid) or over the body positions `seen`; nullptr with `why` when
/// too few were seen or they span no area.
std::unique_ptr<planning::GridPlanner> makePlanner(const PlannerParams& params, const std::vector<Eigen::Vector2d>& seen,
                                                   std::string& why);

/// The arm over ROS for planning::reach: one RELATIVE MotorCommand on arm/command, then its arm/step, its body/tracked
/// and, when a collision learner runs, its collision_state. Blocked: the learner's static model (Eq. 6) was
/// responsible, it saw the body stay put, or it recognised collision-relevant features; without a learner, the
/// body moved less than reach.still_px.
class RosReachArm : public planning::ReachArm {
 public:
  RosReachArm(ros::NodeHandle& nh, const PlannerParams& params, const std::atomic<bool>& stop);
  planning::ReachObservation move(const Eigen::Vector2d& dq) override;
  /// A zero command (up to three, as the first after a start has no frame before it): where the body is now.
  /// @throws std::runtime_error as move().
  planning::ReachObservation observeNow();
  std::uint32_t lastCommand() const { return next_id_ - 1; }
  /// The collision-relevant features of the last command's image [px].
  const std::vector<Eigen::Vector2d>& collisionFeatures() const { return features_; }
  bool armConnected() const { return command_pub_.getNumSubscribers() > 0; }
  void wakeAll();

 private:
  planning::ReachObservation command(const Eigen::Vector2d& dq, bool zero);

  const PlannerParams& params_;
  ros::Publisher command_pub_;
  ros::Subscriber step_sub_, body_sub_, collision_sub_;
  IdMailbox<StepResult> steps_;
  IdMailbox<BodyObservation> bodies_;
  IdMailbox<CollisionState> collisions_;
  // Ids continue after the highest answered on arm/step (the driver's too), so that they rise across commanders.
  std::uint32_t next_id_ = 1;
  std::atomic<std::uint32_t> highest_answered_{0};
  Eigen::Vector2d last_px_ = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> features_;
};

/// The core's feedback and result in the action's messages (all but shortest_steps and the command ids).
ReachFeedback toFeedbackMessage(const planning::ReachFeedback& feedback);
void toResultMessage(const planning::ReachResult& result, ReachResult& msg);

/// planner/path: the body positions of the goal so far and its target [px].
ImagePathPtr toPathMessage(const std::vector<Eigen::Vector2d>& path, const Eigen::Vector2d& target, bool done,
                           bool success, const std::string& frame_id);

/// planner/debug_image: planning::drawReach on `image` (rgb8); nullptr with `why` when it cannot be drawn.
sensor_msgs::ImageConstPtr toDebugImage(const sensor_msgs::Image& image, const planning::GridPlanner& planner,
                                        const planning::ReachDrawing& drawing, std::string& why);

/// rviz markers on the image plane 1 m in front of the camera of `info` (as the Jacobian estimator's): the grid's
/// cells coloured by value (ns "value": red far, green near the target), the greedy action per cell ("policy"),
/// the blocked transitions ("blocked", red bars), the path ("path", green) and the target ("target", black).
visualization_msgs::MarkerArrayPtr plannerMarkers(const planning::GridPlanner& planner,
                                                  const std::vector<Eigen::Vector2d>& path,
                                                  const Eigen::Vector2d& target, const sensor_msgs::CameraInfo& info);

}  // namespace visual_collision_learning

#pragma once

// The experiment's ports (experiment/ports.h) over ROS topics and services, for the ExperimentDriver.

#include "visual_collision_learning/BodyObservation.h"
#include "visual_collision_learning/CollisionState.h"
#include "visual_collision_learning/ExperimentStatus.h"
#include "visual_collision_learning/JacobianGrid.h"
#include "visual_collision_learning/SetObstacles.h"
#include "visual_collision_learning/StepResult.h"
#include "visual_collision_learning/experiment/ports.h"

#include <ros/ros.h>

#include <atomic>
#include <condition_variable>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace visual_collision_learning {

/// Waits on messages keyed by command id; every wait ends on arrival, on timeout or on shutdown.
template <typename M>
class IdMailbox {
 public:
  explicit IdMailbox(const std::atomic<bool>& stop) : stop_(stop) {}
  void put(std::uint32_t id, const boost::shared_ptr<const M>& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    items_[id] = m;
    while (items_.size() > 1000) items_.erase(items_.begin());  // answers nobody waits for any more
    cond_.notify_all();
  }
  /// nullptr on timeout or shutdown.
  boost::shared_ptr<const M> take(std::uint32_t id, double timeout_s);
  void wakeAll() { cond_.notify_all(); }

 private:
  const std::atomic<bool>& stop_;
  std::mutex mutex_;
  std::condition_variable cond_;
  std::map<std::uint32_t, boost::shared_ptr<const M>> items_;
};

class RosArmPort : public experiment::ArmPort {
 public:
  RosArmPort(ros::NodeHandle& nh, const experiment::JointLimits& limits, double step_timeout, const std::atomic<bool>& stop);
  experiment::ArmStep move(const Eigen::Vector2d& q, Mode mode) override;
  experiment::JointLimits jointLimits() const override { return limits_; }
  std::uint32_t commandsSent() const { return commands_; }
  /// Every arm/step seen, the planner's commands too (a phase through the reach action sends none itself).
  std::uint32_t commandsAnswered() const { return answered_; }
  /// Somebody takes the commands and the steps come back (over TCP, both connections are made asynchronously).
  bool connected() const { return command_pub_.getNumSubscribers() > 0 && step_sub_.getNumPublishers() > 0; }
  void wakeAll() { steps_.wakeAll(); }

 private:
  ros::Publisher command_pub_;
  ros::Subscriber step_sub_;
  IdMailbox<StepResult> steps_;
  experiment::JointLimits limits_;
  double step_timeout_;
  const std::atomic<bool>& stop_;
  // Ids continue after the highest answered on arm/step, so that they rise across every commander of the arm (the
  // planner's too): the joins by id keep the newest when full.
  std::uint32_t next_id_ = 1;
  std::atomic<std::uint32_t> highest_answered_{0};
  std::atomic<std::uint32_t> commands_{0};
  std::atomic<std::uint32_t> answered_{0};
};

class RosPerceptionPort : public experiment::PerceptionPort {
 public:
  /// `tracked_topic`: the body the learners follow ("body/tracked", or "body" for the motion cluster).
  RosPerceptionPort(ros::NodeHandle& nh, const std::string& tracked_topic, const std::atomic<bool>& stop);
  std::optional<experiment::BodySighting> body(std::uint32_t command_id, double timeout_s) override;
  std::optional<experiment::BodySighting> trackedBody(std::uint32_t command_id, double timeout_s) override;
  jacobian::JacobianGridSpec jacobianGrid(double timeout_s) override;
  std::optional<experiment::CollisionSighting> collision(std::uint32_t command_id, double timeout_s) override;
  void setCollisionLearning(bool enabled) override;
  bool connected() const { return body_sub_.getNumPublishers() > 0; }
  void wakeAll() {
    bodies_.wakeAll();
    tracked_.wakeAll();
    collisions_.wakeAll();
  }

 private:
  ros::Subscriber body_sub_, tracked_sub_, grid_sub_, collision_sub_;
  ros::ServiceClient set_learning_;
  IdMailbox<BodyObservation> bodies_, tracked_;
  IdMailbox<CollisionState> collisions_;
  std::mutex grid_mutex_;
  JacobianGridConstPtr grid_;
  const std::atomic<bool>& stop_;
};

/// sim/set_obstacles; on a real arm there is no such service and the driver has no scene port.
class RosScenePort : public experiment::ScenePort {
 public:
  RosScenePort(ros::NodeHandle& nh, const sim::SceneConfig& scene)
      : client_(nh.serviceClient<SetObstacles>("sim/set_obstacles")), scene_(scene) {}
  const sim::SceneConfig& description() const override { return scene_; }
  void setObstacles(const std::vector<experiment::ObstaclePlacement>& obstacles) override;
  bool available() { return client_.waitForExistence(ros::Duration(5.0)); }

 private:
  ros::ServiceClient client_;
  sim::SceneConfig scene_;
};

/// experiment/status (latched) and the console, under the driver's logger name.
/// Whether `node` subscribes to each of `topics` as the master knows it (names resolved in this node's namespace).
bool nodeSubscribes(const std::string& node, const std::vector<std::string>& topics);

class RosProgressPort : public experiment::ProgressPort {
 public:
  RosProgressPort(ros::NodeHandle& nh, std::string logger, std::vector<std::string> phases, std::uint32_t seed,
                  const RosArmPort& arm);
  void report(const experiment::Progress& progress) override;
  void info(const std::string& line) override;
  void warn(const std::string& line) override;
  /// The last status: experiment_done, with phase "aborted" when the run failed.
  void finish(bool aborted);

 private:
  ros::Publisher status_pub_;
  std::string logger_;
  std::vector<std::string> phases_;
  std::uint32_t seed_;
  const RosArmPort& arm_;
  std::string phase_;
  ros::WallTime phase_start_;
  std::uint32_t phase_first_command_ = 0;
};

}  // namespace visual_collision_learning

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
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace visual_collision_learning {

/// Waits up to timeout_s [s] for `client`'s service to exist; false on timeout or shutdown (`stop`).
bool waitForService(ros::ServiceClient& client, double timeout_s, const std::atomic<bool>& stop);

/// client.call(srv), given up after timeout_s [s] (roscpp's call has no timeout: a server stuck in its callback
/// would hold the driver for ever). false when the call failed or did not end in time; the call, if still running,
/// ends on its own thread, and its answer is dropped.
template <typename Srv>
bool callWithin(ros::ServiceClient client, Srv& srv, double timeout_s) {
  struct Shared {
    std::mutex mutex;
    std::condition_variable cond;
    bool done = false, ok = false;
    Srv srv;
  };
  auto shared = std::make_shared<Shared>();
  shared->srv = srv;
  std::thread([client, shared]() mutable {
    Srv local = shared->srv;
    const bool ok = client.call(local);
    std::lock_guard<std::mutex> lock(shared->mutex);
    shared->srv = local;
    shared->ok = ok;
    shared->done = true;
    shared->cond.notify_all();
  }).detach();
  std::unique_lock<std::mutex> lock(shared->mutex);
  if (!shared->cond.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return shared->done; })) return false;
  srv = shared->srv;
  return shared->ok;
}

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
  /// A command is sent again at most this often when the arm restarts while it is unanswered.
  static constexpr int kMaxResends = 3;
  RosArmPort(ros::NodeHandle& nh, const experiment::JointLimits& limits, double step_timeout, const std::atomic<bool>& stop);
  /// Waits up to step_timeout for the command's arm/step. A command published while the arm was away (the simulator
  /// restarted) is lost: when the arm's arm/step publisher went away and a subscriber connects to arm/command again
  /// while it is unanswered, it is sent again under a new id (after `on_reconnect`, which puts the scene back), up to
  /// kMaxResends times. A new subscriber alone (a recorder) sends nothing again.
  experiment::ArmStep move(const Eigen::Vector2d& q, Mode mode) override;
  void setOnReconnect(std::function<void()> on_reconnect) { on_reconnect_ = std::move(on_reconnect); }
  experiment::JointLimits jointLimits() const override { return limits_; }
  std::uint32_t commandsSent() const { return commands_; }
  /// Every arm/step seen, the planner's commands too (a phase through the reach action sends none itself).
  std::uint32_t commandsAnswered() const { return answered_; }
  /// Somebody takes the commands and the steps come back (over TCP, both connections are made asynchronously).
  bool connected() const { return command_pub_.getNumSubscribers() > 0 && step_sub_.getNumPublishers() > 0; }
  void wakeAll() { steps_.wakeAll(); }

 private:
  std::uint32_t send(const Eigen::Vector2d& q, Mode mode);

  ros::Publisher command_pub_;
  ros::Subscriber step_sub_;
  std::function<void()> on_reconnect_;
  std::atomic<std::uint32_t> arm_connects_{0};  // subscribers that connected to arm/command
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
  /// std::nullopt when no verdict comes in time; then the learning mode last set is sent again (best effort): a
  /// collision learner unloaded and loaded again starts in its configured mode and would silently stop memorising.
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
  int learning_ = -1;  // the collision learner's mode as last set: -1 never, 0 off, 1 on
  const std::atomic<bool>& stop_;
};

/// sim/set_obstacles; on a real arm there is no such service and the driver has no scene port.
class RosScenePort : public experiment::ScenePort {
 public:
  /// Waits for sim/set_obstacles and its answer this long [s] at most.
  static constexpr double kServiceTimeout = 10.0;
  RosScenePort(ros::NodeHandle& nh, const sim::SceneConfig& scene, const std::atomic<bool>& stop)
      : client_(nh.serviceClient<SetObstacles>("sim/set_obstacles")), scene_(scene), stop_(stop) {}
  const sim::SceneConfig& description() const override { return scene_; }
  /// @throws experiment::PortError naming the service when it is absent, silent or refuses, within kServiceTimeout.
  void setObstacles(const std::vector<experiment::ObstaclePlacement>& obstacles) override;
  /// The obstacles set last, again: a restarted simulator starts with its scene's.
  void restore();
  bool available() { return waitForService(client_, 5.0, stop_); }

 private:
  ros::ServiceClient client_;
  sim::SceneConfig scene_;
  const std::atomic<bool>& stop_;
  std::unique_ptr<std::vector<experiment::ObstaclePlacement>> last_;  // nullptr: never set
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

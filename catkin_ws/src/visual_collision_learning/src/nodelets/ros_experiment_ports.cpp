#include "ros_experiment_ports.h"

#include <algorithm>

#include "jacobian_conversions.h"
#include "scene_params.h"
#include "visual_collision_learning/MotorCommand.h"

#include <ros/master.h>
#include <std_srvs/SetBool.h>

#include <geometry_msgs/Quaternion.h>

#include <chrono>
#include <cmath>

namespace visual_collision_learning {

template <typename M>
boost::shared_ptr<const M> IdMailbox<M>::take(std::uint32_t id, double timeout_s) {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!stop_ && ros::ok() && !items_.count(id)) {
    if (cond_.wait_until(lock, deadline) == std::cv_status::timeout) break;
  }
  auto it = items_.find(id);
  if (it == items_.end()) return nullptr;
  boost::shared_ptr<const M> m = it->second;
  items_.erase(it);
  return m;
}

bool waitForService(ros::ServiceClient& client, double timeout_s, const std::atomic<bool>& stop) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (!stop && ros::ok()) {
    if (client.exists()) return true;
    if (ros::WallTime::now() > deadline) return false;
    ros::WallDuration(0.1).sleep();
  }
  return false;
}

RosArmPort::RosArmPort(ros::NodeHandle& nh, const experiment::JointLimits& limits, double step_timeout,
                       const std::atomic<bool>& stop)
    : steps_(stop), limits_(limits), step_timeout_(step_timeout), stop_(stop) {
  command_pub_ = nh.advertise<MotorCommand>("arm/command", 10, [this](const ros::SingleSubscriberPublisher&) {
    ++arm_connects_;
  });
  step_sub_ = nh.subscribe<StepResult>("arm/step", 50, [this](const StepResultConstPtr& m) {
    ++answered_;
    if (m->id > highest_answered_) highest_answered_ = m->id;
    steps_.put(m->id, m);
  });
}

std::uint32_t RosArmPort::send(const Eigen::Vector2d& q, Mode mode) {
  MotorCommandPtr cmd = boost::make_shared<MotorCommand>();
  cmd->header.stamp = ros::Time::now();
  next_id_ = std::max(next_id_, highest_answered_ + 1);
  cmd->id = next_id_++;
  cmd->mode = mode == Mode::kRelative ? MotorCommand::RELATIVE : MotorCommand::ABSOLUTE;
  cmd->q = {q[0], q[1]};
  command_pub_.publish(MotorCommandConstPtr(cmd));
  ++commands_;
  return cmd->id;
}

experiment::ArmStep RosArmPort::move(const Eigen::Vector2d& q, Mode mode) {
  StepResultConstPtr step;
  std::uint32_t id = 0;
  for (int resends = 0; !step; ++resends) {
    if (stop_ || !ros::ok()) throw experiment::PortError("shutting down");
    const std::uint32_t connects = arm_connects_;
    bool arm_away = step_sub_.getNumPublishers() == 0;  // nobody answers arm/step: the command may go nowhere
    id = send(q, mode);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(step_timeout_);
    ros::WallTime reconnected;  // zero: no new subscriber since the command went out
    while (!step && !stop_ && ros::ok()) {
      step = steps_.take(id, 0.1);
      if (step) break;
      const ros::WallTime now = ros::WallTime::now();
      if (now > deadline) break;
      if (step_sub_.getNumPublishers() == 0) arm_away = true;
      if (reconnected.isZero() && arm_connects_ != connects) reconnected = now;
      // Only an arm that went away (its arm/step publisher gone) and came back lost the command. A subscriber that
      // connects meanwhile (a recorder, rostopic echo) is no restart: resending a RELATIVE command to an arm still
      // busy with it would move it twice. A grace second for the new arm's connections.
      if (arm_away && !reconnected.isZero() && now - reconnected > ros::WallDuration(1.0) && resends < kMaxResends &&
          command_pub_.getNumSubscribers() > 0 && step_sub_.getNumPublishers() > 0) {
        break;
      }
    }
    if (stop_ || !ros::ok()) throw experiment::PortError("shutting down");
    if (step) break;
    if (ros::WallTime::now() > deadline || resends >= kMaxResends) {
      throw experiment::PortError("no arm/step for command " + std::to_string(id) + " within " +
                                  std::to_string(step_timeout_) + " s (after " + std::to_string(resends) +
                                  " resends): is the arm (simulator) running?");
    }
    ROS_WARN("the arm came back (it left arm/step, then subscribed to arm/command again) while command %u was "
             "unanswered: sending it again", id);
    if (on_reconnect_) on_reconnect_();
  }
  if (step->q_before.size() != 2 || step->q_after.size() != 2 || step->dq_commanded.size() != 2) {
    throw experiment::PortError("arm/step for command " + std::to_string(id) + " does not carry 2 joints");
  }
  for (const double v : {step->q_before[0], step->q_before[1], step->q_after[0], step->q_after[1]}) {
    // A real arm's adapter refuses so without joint states: no phase can go on without knowing where the arm is.
    if (!std::isfinite(v)) {
      throw experiment::PortError("arm/step for command " + std::to_string(id) + " has no joint readings: " + step->reason);
    }
  }
  experiment::ArmStep out;
  out.id = step->id;
  out.accepted = step->accepted;
  out.clamped = step->clamped;
  out.reason = step->reason;
  out.q_before = Eigen::Vector2d(step->q_before[0], step->q_before[1]);
  out.q_after = Eigen::Vector2d(step->q_after[0], step->q_after[1]);
  out.dq_commanded = Eigen::Vector2d(step->dq_commanded[0], step->dq_commanded[1]);
  return out;
}

namespace {

std::optional<experiment::BodySighting> toSighting(const BodyObservationConstPtr& m) {
  if (!m) return std::nullopt;
  experiment::BodySighting b;
  b.id = m->id;
  b.found = m->found;
  b.position = Eigen::Vector2d(m->position.x, m->position.y);
  b.reason = m->reason;
  return b;
}

}  // namespace

RosPerceptionPort::RosPerceptionPort(ros::NodeHandle& nh, const std::string& tracked_topic, const std::atomic<bool>& stop)
    : bodies_(stop), tracked_(stop), collisions_(stop), stop_(stop) {
  collision_sub_ = nh.subscribe<CollisionState>("collision_state", 50,
                                                [this](const CollisionStateConstPtr& m) { collisions_.put(m->id, m); });
  set_learning_ = nh.serviceClient<std_srvs::SetBool>("collision_learner/set_learning");
  body_sub_ = nh.subscribe<BodyObservation>("body", 50, [this](const BodyObservationConstPtr& m) { bodies_.put(m->id, m); });
  tracked_sub_ = nh.subscribe<BodyObservation>(tracked_topic, 50,
                                               [this](const BodyObservationConstPtr& m) { tracked_.put(m->id, m); });
  grid_sub_ = nh.subscribe<JacobianGrid>("jacobian_grid", 1, [this](const JacobianGridConstPtr& m) {
    std::lock_guard<std::mutex> lock(grid_mutex_);
    grid_ = m;
  });
}

std::optional<experiment::BodySighting> RosPerceptionPort::body(std::uint32_t command_id, double timeout_s) {
  return toSighting(bodies_.take(command_id, timeout_s));
}

std::optional<experiment::BodySighting> RosPerceptionPort::trackedBody(std::uint32_t command_id, double timeout_s) {
  return toSighting(tracked_.take(command_id, timeout_s));
}

jacobian::JacobianGridSpec RosPerceptionPort::jacobianGrid(double timeout_s) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (!stop_ && ros::ok()) {
    {
      std::lock_guard<std::mutex> lock(grid_mutex_);
      if (grid_) return fromMessage(*grid_).spec();
    }
    if (ros::WallTime::now() > deadline) break;
    ros::WallDuration(0.05).sleep();
  }
  if (stop_ || !ros::ok()) throw experiment::PortError("shutting down");
  throw experiment::PortError("no jacobian_grid within " + std::to_string(timeout_s) +
                              " s: is the Jacobian estimator running?");
}

std::optional<experiment::CollisionSighting> RosPerceptionPort::collision(std::uint32_t command_id, double timeout_s) {
  const CollisionStateConstPtr m = collisions_.take(command_id, timeout_s);
  if (!m) {
    // A learner loaded again starts in its configured mode: if that is why the verdict is missing, give it ours.
    if (learning_ >= 0 && !stop_ && ros::ok()) {
      try {
        setCollisionLearning(learning_ == 1);
        ROS_WARN("no collision_state for command %u: set_learning(%s) sent again, in case the collision learner "
                 "restarted", command_id, learning_ == 1 ? "true" : "false");
      } catch (const experiment::PortError& e) {
        ROS_WARN("no collision_state for command %u, and %s", command_id, e.what());
      }
    }
    return std::nullopt;
  }
  experiment::CollisionSighting c;
  c.id = m->id;
  c.responsible_model = m->responsible_model;
  c.collision = m->collision;
  c.memorised = m->memorised;
  return c;
}

void RosPerceptionPort::setCollisionLearning(bool enabled) {
  const double timeout_s = 10.0;
  if (!waitForService(set_learning_, timeout_s, stop_)) {
    if (stop_ || !ros::ok()) throw experiment::PortError("shutting down");
    throw experiment::PortError("no collision_learner/set_learning service within 10 s: is the collision learner running?");
  }
  std_srvs::SetBool srv;
  srv.request.data = enabled;
  if (!callWithin(set_learning_, srv, timeout_s)) {
    throw experiment::PortError(std::string("collision_learner/set_learning(") + (enabled ? "true" : "false") +
                                ") did not answer within 10 s");
  }
  if (!srv.response.success) {
    throw experiment::PortError("collision_learner/set_learning refused: " + srv.response.message);
  }
  learning_ = enabled ? 1 : 0;
}

void RosScenePort::setObstacles(const std::vector<experiment::ObstaclePlacement>& obstacles) {
  SetObstacles srv;
  // The scene's own obstacles stay: the phases place and lift only their test boxes.
  for (const sim::Box& box : scene_.obstacles) srv.request.obstacles.push_back(boxToMsg(box));
  for (const experiment::ObstaclePlacement& o : obstacles) {
    Obstacle msg;
    msg.name = o.name;
    msg.pose.position.x = o.position[0];
    msg.pose.position.y = o.position[1];
    msg.pose.position.z = o.position[2];
    msg.pose.orientation.z = std::sin(o.yaw / 2);
    msg.pose.orientation.w = std::cos(o.yaw / 2);
    msg.size.x = o.size[0];
    msg.size.y = o.size[1];
    msg.size.z = o.size[2];
    srv.request.obstacles.push_back(msg);
  }
  const std::string what = "sim/set_obstacles (" + std::to_string(srv.request.obstacles.size()) + " obstacles)";
  if (!waitForService(client_, kServiceTimeout, stop_)) {
    if (stop_ || !ros::ok()) throw experiment::PortError("shutting down");
    throw experiment::PortError("no " + what + " service within 10 s: is the simulator running?");
  }
  if (!callWithin(client_, srv, kServiceTimeout)) throw experiment::PortError(what + " did not answer within 10 s");
  if (!srv.response.success) throw experiment::PortError(what + " refused: " + srv.response.message);
  last_ = std::make_unique<std::vector<experiment::ObstaclePlacement>>(obstacles);
}

void RosScenePort::restore() {
  if (!last_) return;
  const std::vector<experiment::ObstaclePlacement> obstacles = *last_;
  setObstacles(obstacles);
  ROS_WARN("the simulator came back: its %zu obstacle(s) set again", obstacles.size());
}

bool nodeSubscribes(const std::string& node, const std::vector<std::string>& topics) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  if (!ros::master::execute("getSystemState", args, result, payload, false) || payload.size() < 2) return false;
  const std::string who = ros::names::resolve(node);
  XmlRpc::XmlRpcValue& subscribers = payload[1];  // [[topic, [node, ...]], ...]
  for (const std::string& topic : topics) {
    const std::string name = ros::names::resolve(topic);
    bool found = false;
    for (int i = 0; i < subscribers.size() && !found; ++i) {
      if (static_cast<std::string>(subscribers[i][0]) != name) continue;
      for (int k = 0; k < subscribers[i][1].size() && !found; ++k) found = static_cast<std::string>(subscribers[i][1][k]) == who;
    }
    if (!found) return false;
  }
  return true;
}

RosProgressPort::RosProgressPort(ros::NodeHandle& nh, std::string logger, std::vector<std::string> phases,
                                 std::uint32_t seed, const RosArmPort& arm)
    : logger_(std::move(logger)), phases_(std::move(phases)), seed_(seed), arm_(arm) {
  // A lost status loses a probe's label (the evaluator scores probes by it) or a phase's end: queues hold bursts.
  status_pub_ = nh.advertise<ExperimentStatus>("experiment/status", 1000, true);
}

void RosProgressPort::report(const experiment::Progress& p) {
  if (p.phase != phase_) {
    phase_ = p.phase;
    phase_start_ = ros::WallTime::now();
    phase_first_command_ = arm_.commandsAnswered();
  }
  ExperimentStatusPtr s = boost::make_shared<ExperimentStatus>();
  s->header.stamp = ros::Time::now();
  s->phases = phases_;
  // The evaluator scores a probe by the set it belongs to; a phase's last status names the phase.
  s->phase = p.phase_done ? p.phase : p.probe_set;
  s->index = p.index;
  s->total = p.total;
  s->phase_done = p.phase_done;
  s->experiment_done = false;
  s->phase_wall_s = (ros::WallTime::now() - phase_start_).toSec();
  s->commands = arm_.commandsAnswered() - phase_first_command_;
  s->seed = seed_;
  s->probe_id = p.probe_id;
  status_pub_.publish(ExperimentStatusConstPtr(s));
}

void RosProgressPort::info(const std::string& line) { ROS_INFO_STREAM_NAMED(logger_, line); }
void RosProgressPort::warn(const std::string& line) { ROS_WARN_STREAM_NAMED(logger_, line); }

void RosProgressPort::finish(bool aborted) {
  ExperimentStatusPtr s = boost::make_shared<ExperimentStatus>();
  s->header.stamp = ros::Time::now();
  s->phases = phases_;
  // Not a phase's end (each phase reported its own, with its wall time and commands): the run's.
  s->phase = aborted ? "aborted" : "done";
  s->phase_done = false;
  s->experiment_done = true;
  s->seed = seed_;
  status_pub_.publish(ExperimentStatusConstPtr(s));
}

template class IdMailbox<StepResult>;
template class IdMailbox<BodyObservation>;
template class IdMailbox<CollisionState>;

}  // namespace visual_collision_learning

// Runs the experiment's phases (config/experiment.yaml) against the arm: it sends motor commands and
// waits for their answers and for the learners' outputs, so the pipeline runs in lockstep. It may know
// the scene (to lay out test sets and obstacles) but never feeds ground truth to a learner.
#include "param_reader.h"
#include "scene_params.h"

#include "visual_collision_learning/BodyObservation.h"
#include "visual_collision_learning/ExperimentStatus.h"
#include "visual_collision_learning/MotorCommand.h"
#include "visual_collision_learning/SetObstacles.h"
#include "visual_collision_learning/StepResult.h"
#include "visual_collision_learning/experiment/body_acquisition_plan.h"

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

#include <array>
#include <atomic>
#include <condition_variable>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

namespace visual_collision_learning {

class ExperimentDriverNodelet : public nodelet::Nodelet {
 public:
  ~ExperimentDriverNodelet() override {
    stop_ = true;
    cond_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void onInit() override;
  void run();
  void runBodyAcquisition();
  void runJacobianLearning();
  void clearObstacles();
  /// Sends a command and waits for its arm/step; throws on timeout or shutdown.
  StepResultConstPtr command(const Eigen::Vector2d& q, std::uint8_t mode);
  /// Waits for the body observation of command `id`; nullptr on timeout.
  BodyObservationConstPtr waitBody(std::uint32_t id, double timeout);
  void publishStatus(const std::string& phase, std::uint32_t index, std::uint32_t total, bool phase_done, bool done,
                     std::uint32_t probe_id = 0);
  bool running() const { return !stop_ && ros::ok(); }

  // Subscriptions
  ros::Subscriber step_sub_, body_sub_;
  ros::ServiceClient set_obstacles_;

  // Publications
  ros::Publisher command_pub_, status_pub_;

  // Processing state
  std::vector<std::string> phases_;
  experiment::BodyAcquisitionParams body_params_;
  double step_timeout_ = 10.0, body_timeout_ = 10.0;
  std::uint32_t seed_ = 1;
  std::array<int, 2> grid_n_{{11, 11}};
  std::array<double, 2> grid_dq_{{0.0872664626, 0.1745329252}};  // the paper's 5 and 10 deg
  int held_out_ = 40;
  std::mutex mutex_;
  std::condition_variable cond_;
  std::map<std::uint32_t, StepResultConstPtr> steps_;
  std::map<std::uint32_t, BodyObservationConstPtr> bodies_;
  std::uint32_t next_id_ = 1;
  std::uint32_t phase_commands_ = 0;
  ros::WallTime phase_start_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

void ExperimentDriverNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  try {
    ParamReader p = ParamReader::fromNodeHandle(pnh);
    int seed = 1;
    p.get("seed", seed);
    seed_ = static_cast<std::uint32_t>(seed);
    std::string phases = "all";
    p.get("phases", phases);
    if (phases == "all") phases = "body_acquisition,jacobian_learning";
    std::stringstream list(phases);
    for (std::string name; std::getline(list, name, ',');) {
      name.erase(0, name.find_first_not_of(" \t"));
      name.erase(name.find_last_not_of(" \t") + 1);
      if (name.empty()) continue;
      if (name != "body_acquisition" && name != "jacobian_learning") {
        throw ParamError(p.fullName("phases") + ": unknown phase '" + name + "' (known: body_acquisition, jacobian_learning)");
      }
      phases_.push_back(name);
    }
    if (phases_.empty()) throw ParamError(p.fullName("phases") + ": no phase to run");
    p.get("step_timeout", step_timeout_);
    if (!(step_timeout_ > 0)) throw ParamError(p.fullName("step_timeout") + ": must be > 0 s");
    // The scene tells the joint range to sample; the learners never get it.
    ParamReader scene_params = p.child("scene");
    const sim::SceneConfig scene = readScene(scene_params);
    body_params_.q_min = scene.arm.q_min;
    body_params_.q_max = scene.arm.q_max;
    ParamReader body = p.child("body_acquisition");
    body.get("poses", body_params_.poses);
    body.get("min_step", body_params_.min_step);
    body.get("max_step", body_params_.max_step);
    body.get("body_timeout", body_timeout_);
    body.rejectUnknown();
    body_params_.seed = seed_;
    body_params_.validate();
    ParamReader jac = p.child("jacobian_learning");
    jac.get("n1", grid_n_[0]);
    jac.get("n2", grid_n_[1]);
    jac.get("dq", grid_dq_);
    jac.get("held_out", held_out_);
    jac.rejectUnknown();
    if (grid_n_[0] < 2 || grid_n_[1] < 2 || grid_n_[0] > 100 || grid_n_[1] > 100) {
      throw ParamError(jac.fullName("n1") + "/n2: must be in [2, 100]");
    }
    if (!(grid_dq_[0] > 0 && grid_dq_[1] > 0 && grid_dq_[0] < 0.5 && grid_dq_[1] < 0.5)) {
      throw ParamError(jac.fullName("dq") + ": test displacements must be in (0, 0.5) rad");
    }
    if (held_out_ < 0 || held_out_ > 10000) throw ParamError(jac.fullName("held_out") + ": must be in [0, 10000]");
    p.rejectUnknown();
  } catch (const std::exception& e) {
    NODELET_FATAL("invalid parameter %s", e.what());
    throw;
  }
  command_pub_ = nh.advertise<MotorCommand>("arm/command", 10);
  status_pub_ = nh.advertise<ExperimentStatus>("experiment/status", 10, true);
  step_sub_ = nh.subscribe<StepResult>("arm/step", 50, [this](const StepResultConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    steps_[m->id] = m;
    cond_.notify_all();
  });
  body_sub_ = nh.subscribe<BodyObservation>("body", 50, [this](const BodyObservationConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    bodies_[m->id] = m;
    cond_.notify_all();
  });
  set_obstacles_ = nh.serviceClient<SetObstacles>("sim/set_obstacles");
  thread_ = std::thread(&ExperimentDriverNodelet::run, this);
}

void ExperimentDriverNodelet::publishStatus(const std::string& phase, std::uint32_t index, std::uint32_t total,
                                            bool phase_done, bool done, std::uint32_t probe_id) {
  ExperimentStatusPtr s = boost::make_shared<ExperimentStatus>();
  s->header.stamp = ros::Time::now();
  s->phases = phases_;
  s->phase = phase;
  s->index = index;
  s->total = total;
  s->phase_done = phase_done;
  s->experiment_done = done;
  s->phase_wall_s = (ros::WallTime::now() - phase_start_).toSec();
  s->commands = phase_commands_;
  s->seed = seed_;
  s->probe_id = probe_id;
  status_pub_.publish(ExperimentStatusConstPtr(s));
}

StepResultConstPtr ExperimentDriverNodelet::command(const Eigen::Vector2d& q, std::uint8_t mode) {
  MotorCommandPtr cmd = boost::make_shared<MotorCommand>();
  cmd->header.stamp = ros::Time::now();
  cmd->id = next_id_++;
  cmd->mode = mode;
  cmd->q = {q[0], q[1]};
  command_pub_.publish(MotorCommandConstPtr(cmd));
  ++phase_commands_;
  std::unique_lock<std::mutex> lock(mutex_);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(step_timeout_);
  while (running() && !steps_.count(cmd->id)) {
    if (cond_.wait_until(lock, deadline) == std::cv_status::timeout && !steps_.count(cmd->id)) {
      throw std::runtime_error("no arm/step for command " + std::to_string(cmd->id) + " within " +
                               std::to_string(step_timeout_) + " s: is the arm (simulator) running?");
    }
  }
  if (!running()) throw std::runtime_error("shutting down");
  StepResultConstPtr step = steps_[cmd->id];
  steps_.erase(cmd->id);
  return step;
}

BodyObservationConstPtr ExperimentDriverNodelet::waitBody(std::uint32_t id, double timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  while (running() && !bodies_.count(id)) {
    if (cond_.wait_until(lock, deadline) == std::cv_status::timeout) break;
  }
  auto it = bodies_.find(id);
  if (it == bodies_.end()) return nullptr;
  BodyObservationConstPtr body = it->second;
  bodies_.erase(it);
  return body;
}

void ExperimentDriverNodelet::run() {
  try {
    // Wait for the arm and the learners to be connected before the first command.
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30.0);
    while (running() && (command_pub_.getNumSubscribers() == 0 || body_sub_.getNumPublishers() == 0)) {
      if (ros::WallTime::now() > deadline) throw std::runtime_error("nobody subscribes to arm/command or publishes body");
      ros::WallDuration(0.05).sleep();
    }
    // Subscriptions connect asynchronously: zero moves until one comes back as a body observation prove
    // that the whole chain (arm, SIFT, body detector) is up, so the first probe is not lost.
    bool chain_up = false;
    for (int k = 0; k < 30 && running() && !chain_up; ++k) {
      chain_up = waitBody(command(Eigen::Vector2d::Zero(), MotorCommand::RELATIVE)->id, 1.0) != nullptr;
    }
    if (!chain_up) throw std::runtime_error("no body observation for 30 warm-up commands: is the body detector running?");
    for (const std::string& phase : phases_) {
      if (!running()) return;
      phase_start_ = ros::WallTime::now();
      phase_commands_ = 0;
      if (phase == "body_acquisition") runBodyAcquisition();
      if (phase == "jacobian_learning") runJacobianLearning();
    }
    publishStatus(phases_.back(), 0, 0, true, true);
    NODELET_INFO("experiment done: %zu phase(s)", phases_.size());
  } catch (const std::exception& e) {
    if (running()) NODELET_FATAL("experiment aborted: %s", e.what());
    publishStatus("aborted", 0, 0, true, true);
  }
}

void ExperimentDriverNodelet::clearObstacles() {
  SetObstacles clear;
  if (set_obstacles_.waitForExistence(ros::Duration(5.0))) {
    if (!set_obstacles_.call(clear) || !clear.response.success) {
      throw std::runtime_error("sim/set_obstacles refused to clear the scene: " + clear.response.message);
    }
  } else {
    NODELET_WARN("no sim/set_obstacles service (a real arm?): make sure the workspace is clear");
  }
}

void ExperimentDriverNodelet::runJacobianLearning() {
  clearObstacles();
  const Eigen::Vector2d q_min(body_params_.q_min[0], body_params_.q_min[1]);
  const Eigen::Vector2d q_max(body_params_.q_max[0], body_params_.q_max[1]);
  const Eigen::Vector2d step((q_max - q_min).cwiseQuotient(Eigen::Vector2d(grid_n_[0] - 1, grid_n_[1] - 1)));
  const auto nodes = static_cast<std::uint32_t>(grid_n_[0] * grid_n_[1]);
  const auto total = nodes + static_cast<std::uint32_t>(held_out_);
  std::uint32_t done = 0;
  publishStatus("jacobian_learning", 0, total, false, false);
  for (int i = 0; i < grid_n_[0] && running(); ++i) {
    for (int j = 0; j < grid_n_[1] && running(); ++j) {
      const Eigen::Vector2d node = q_min + Eigen::Vector2d(i * step[0], j * step[1]);
      // The paper's four tests, +-dq on each joint, returning to the node between tests. On a joint limit
      // the outward test would be clamped to nothing: it becomes a half-size inward one instead.
      std::vector<Eigen::Vector2d> tests;
      for (int axis = 0; axis < 2; ++axis) {
        for (int sign : {1, -1}) {
          Eigen::Vector2d dq = Eigen::Vector2d::Zero();
          dq[axis] = sign * grid_dq_[axis];
          if (node[axis] + dq[axis] > q_max[axis] + 1e-9 || node[axis] + dq[axis] < q_min[axis] - 1e-9) dq[axis] *= -0.5;
          tests.push_back(dq);
        }
      }
      for (const Eigen::Vector2d& dq : tests) {
        command(node, MotorCommand::ABSOLUTE);
        const StepResultConstPtr probe = command(dq, MotorCommand::RELATIVE);
        if (!waitBody(probe->id, body_timeout_)) NODELET_WARN("jacobian_learning: no body for command %u", probe->id);
        publishStatus("jacobian_learning", done, total, false, false, probe->id);
      }
      ++done;
      if (done % 11 == 0 || done == nodes) {
        NODELET_INFO("[jacobian_learning] %u/%u grid postures (%u commands)", done, nodes, phase_commands_);
      }
    }
  }
  // Held-out commands: random postures off the grid, random small displacements, never learned from.
  experiment::BodyAcquisitionParams held = body_params_;
  held.poses = std::max(1, held_out_);
  held.seed = seed_ * 7919u + 17u;
  const std::vector<experiment::BodyProbe> plan = experiment::makeBodyAcquisitionPlan(held);
  for (int k = 0; k < held_out_ && running(); ++k) {
    command(plan[k].posture, MotorCommand::ABSOLUTE);
    const StepResultConstPtr probe = command(plan[k].displacement, MotorCommand::RELATIVE);
    waitBody(probe->id, body_timeout_);
    ++done;
    publishStatus("jacobian_prediction", done, total, false, false, probe->id);
  }
  NODELET_INFO("[jacobian_learning] %d held-out commands done", held_out_);
  publishStatus("jacobian_learning", total, total, true, false);
}

void ExperimentDriverNodelet::runBodyAcquisition() {
  const std::vector<experiment::BodyProbe> plan = experiment::makeBodyAcquisitionPlan(body_params_);
  clearObstacles();  // the phase runs in the obstacle-free scene
  const auto total = static_cast<std::uint32_t>(plan.size());
  std::uint32_t found = 0;
  publishStatus("body_acquisition", 0, total, false, false);
  for (std::uint32_t i = 0; i < total && running(); ++i) {
    command(plan[i].posture, MotorCommand::ABSOLUTE);
    const StepResultConstPtr probe = command(plan[i].displacement, MotorCommand::RELATIVE);
    const BodyObservationConstPtr body = waitBody(probe->id, body_timeout_);
    found += body && body->found ? 1 : 0;
    if (!body) NODELET_WARN("body_acquisition: no body observation for command %u", probe->id);
    publishStatus("body_acquisition", i + 1, total, false, false, probe->id);
    if ((i + 1) % 10 == 0 || i + 1 == total) {
      NODELET_INFO("[body_acquisition] %u/%u probes, body found in %.1f%%", i + 1, total, 100.0 * found / (i + 1));
    }
  }
  publishStatus("body_acquisition", total, total, true, false);
}

}  // namespace visual_collision_learning

PLUGINLIB_EXPORT_CLASS(visual_collision_learning::ExperimentDriverNodelet, nodelet::Nodelet)

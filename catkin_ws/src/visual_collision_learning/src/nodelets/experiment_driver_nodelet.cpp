// Runs the experiment's phases (experiment/phase.h; config/experiment.yaml, one section per phase) in a
// thread of their own, through the ports over ROS (ros_experiment_ports.h). It may know the scene, to
// lay out test sets and obstacles, but never feeds ground truth to a learner.
#include "body_tracking_conversions.h"
#include "param_reader.h"
#include "ros_experiment_ports.h"
#include "ros_reach_port.h"
#include "scene_params.h"

#include "visual_collision_learning/MotorCommand.h"
#include "visual_collision_learning/common/config_error.h"
#include "visual_collision_learning/experiment/phase.h"

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

#include <algorithm>
#include <atomic>
#include <memory>
#include <thread>

namespace visual_collision_learning {

namespace {

/// A phase's section of the parameter server as the experiment core reads it.
class ParamSection : public experiment::ConfigSource {
 public:
  explicit ParamSection(ParamReader reader) : reader_(std::move(reader)) {}
  std::string name() const override { return reader_.name(); }
  bool has(const std::string& key) const override { return reader_.has(key); }
  std::vector<double> numbers(const std::string& key) override {
    if (!reader_.has(key)) throw ConfigError(fullName(key), "required, but missing (config/experiment.yaml)");
    std::vector<double> v;
    try {
      reader_.get(key, v);
    } catch (const ParamError&) {
      double x = 0;
      reader_.get(key, x);
      v = {x};
    }
    return v;
  }
  using ConfigSource::numbers;
  bool flag(const std::string& key) override {
    if (!reader_.has(key)) throw ConfigError(fullName(key), "required, but missing (config/experiment.yaml)");
    bool b = false;
    try {
      reader_.get(key, b);
    } catch (const ParamError&) {
      return ConfigSource::flag(key);
    }
    return b;
  }
  void rejectUnknown() const { reader_.rejectUnknown(); }

 private:
  ParamReader reader_;
};

}  // namespace

class ExperimentDriverNodelet : public nodelet::Nodelet {
 public:
  ~ExperimentDriverNodelet() override {
    stop_ = true;
    if (arm_) arm_->wakeAll();
    if (perception_) perception_->wakeAll();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void onInit() override;
  void run();
  /// Zero moves until one comes back as a body observation: the chain (arm, SIFT, body detector) is up.
  void warmUp();

  // Ports over ROS
  std::unique_ptr<RosArmPort> arm_;
  std::unique_ptr<RosPerceptionPort> perception_;
  std::unique_ptr<RosScenePort> scene_;
  std::unique_ptr<RosProgressPort> progress_;
  std::unique_ptr<RosReachPort> reach_;

  // Processing state
  std::vector<experiment::PlannedPhase> phases_;
  std::uint32_t seed_ = 1;
  std::uint32_t commands_in_flight_ = 1;
  std::string recorder_;  // a node (rosbag record) that must subscribe before the first command; empty: none
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

void ExperimentDriverNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  std::vector<std::string> names;
  experiment::JointLimits limits;
  sim::SceneConfig scene;
  double step_timeout = 10.0;
  std::string tracked_topic;
  try {
    ParamReader p = ParamReader::fromNodeHandle(pnh);
    int seed = 1;
    p.get("seed", seed);
    if (seed < 0) throw ParamError(p.fullName("seed") + ": must be >= 0");
    seed_ = static_cast<std::uint32_t>(seed);
    std::string phases = "all";
    p.get("phases", phases);
    names = experiment::parsePhaseList(phases);
    p.get("step_timeout", step_timeout);
    if (!(step_timeout > 0)) throw ParamError(p.fullName("step_timeout") + ": must be > 0 s");
    int in_flight = 1;
    p.get("commands_in_flight", in_flight);
    if (in_flight < 1 || in_flight > 8) throw ParamError(p.fullName("commands_in_flight") + ": must be in [1, 8] (the topics queue 10)");
    commands_in_flight_ = static_cast<std::uint32_t>(in_flight);
    tracked_topic = readBodyTopic(p);  // the body the learners follow: the Jacobian sweep waits for it
    p.get("wait_for_recorder", recorder_);
    // The arm's joint limits: the scene's, for the simulator. The learners never get the scene.
    ParamReader scene_params = p.child("scene");
    scene = readScene(scene_params);
    limits.q_min = Eigen::Vector2d(scene.arm.q_min[0], scene.arm.q_min[1]);
    limits.q_max = Eigen::Vector2d(scene.arm.q_max[0], scene.arm.q_max[1]);
    // Every registered phase has a section; only those that run are read (and checked for unknown keys).
    std::vector<std::unique_ptr<ParamSection>> sections;
    for (const experiment::PhaseInfo& info : experiment::phaseRegistry()) {
      if (std::find(names.begin(), names.end(), info.name) == names.end()) p.ignore(info.name);
    }
    phases_ = experiment::makePhases(names, [&](const std::string& name) -> experiment::ConfigSource& {
      sections.push_back(std::make_unique<ParamSection>(p.child(name)));
      return *sections.back();
    });
    for (const auto& s : sections) s->rejectUnknown();
    p.rejectUnknown();
  } catch (const std::exception& e) {
    NODELET_FATAL("invalid parameter %s", e.what());
    throw;
  }
  arm_ = std::make_unique<RosArmPort>(nh, limits, step_timeout, stop_);
  perception_ = std::make_unique<RosPerceptionPort>(nh, tracked_topic, stop_);
  scene_ = std::make_unique<RosScenePort>(nh, scene, stop_);
  progress_ = std::make_unique<RosProgressPort>(nh, "ros.visual_collision_learning." + getName(), names, seed_, *arm_);
  reach_ = std::make_unique<RosReachPort>(nh, stop_);
  thread_ = std::thread(&ExperimentDriverNodelet::run, this);
}

void ExperimentDriverNodelet::warmUp() {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30.0);
  while (!stop_ && ros::ok() && (!arm_->connected() || !perception_->connected())) {
    if (ros::WallTime::now() > deadline) {
      throw experiment::PortError(std::string("within 30 s nobody ") +
                                  (arm_->connected() ? "publishes body (the body detector)"
                                                     : "subscribes to arm/command and publishes arm/step (the arm)"));
    }
    ros::WallDuration(0.05).sleep();
  }
  // A bag re-run offline needs the first commands and frames: wait for the recorder to subscribe to them.
  if (!recorder_.empty()) {
    while (!stop_ && ros::ok() && !nodeSubscribes(recorder_, {"arm/command", "arm/step", "stereo/left/image_raw"})) {
      if (ros::WallTime::now() > deadline) {
        throw experiment::PortError(recorder_ + " (wait_for_recorder) did not subscribe to arm/command, arm/step and "
                                    "stereo/left/image_raw within 30 s");
      }
      ros::WallDuration(0.1).sleep();
    }
    ros::WallDuration(1.0).sleep();  // registered at the master; its connections follow
  }
  // Subscriptions connect asynchronously: the first probe must not be lost to a chain still connecting.
  // A body that comes late (a loaded machine: SIFT behind) still says the chain is up.
  std::vector<std::uint32_t> sent;
  for (int k = 0; k < 30 && !stop_ && ros::ok(); ++k) {
    sent.push_back(arm_->move(Eigen::Vector2d::Zero(), experiment::ArmPort::Mode::kRelative).id);
    for (std::uint32_t id : sent) {
      if (perception_->body(id, id == sent.back() ? 1.0 : 0.0)) return;
    }
  }
  throw experiment::PortError("no body observation (body) for 30 warm-up commands, 1 s each: is the body detector "
                              "running?");
}

void ExperimentDriverNodelet::run() {
  try {
    warmUp();
    experiment::ScenePort* scene = scene_->available() ? scene_.get() : nullptr;
    if (!scene) NODELET_WARN("no sim/set_obstacles service within 5 s: no scene port (a real arm?)");
    if (scene) arm_->setOnReconnect([this] { scene_->restore(); });  // a restarted simulator has its scene's obstacles
    experiment::PhaseContext context{*arm_, *perception_, scene, *progress_, seed_, reach_.get(), commands_in_flight_};
    experiment::runPhases(phases_, context);
    progress_->finish(false);
    NODELET_INFO("experiment done: %zu phase(s)", phases_.size());
  } catch (const std::exception& e) {
    if (!stop_ && ros::ok()) NODELET_FATAL("experiment aborted: %s", e.what());
    progress_->finish(true);
  }
}

}  // namespace visual_collision_learning

PLUGINLIB_EXPORT_CLASS(visual_collision_learning::ExperimentDriverNodelet, nodelet::Nodelet)

// A real arm behind a joint position controller (ros_control's JointGroupPositionController) as the learners know
// the simulator: MotorCommands in on arm/command, Float64MultiArray targets out, and each command answered on
// arm/step once the joint states show the motion ended, together with one camera image on stereo/left/image_raw
// stamped as its StepResult (arm_interface::StepExecutor). The camera may stream at any rate and transport.
#include "arm_interface_conversions.h"
#include "image_transport_check.h"
#include "param_reader.h"

#include "visual_collision_learning/arm_interface/step_executor.h"

#include <image_transport/image_transport.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>

#include <algorithm>
#include <memory>
#include <mutex>

namespace visual_collision_learning {

namespace {

/// An image with the camera_info that was current when it came.
struct CameraFrame {
  sensor_msgs::ImageConstPtr image;
  sensor_msgs::CameraInfoConstPtr info;
};

std::int64_t stampOrNow(const ros::Time& stamp) { return static_cast<std::int64_t>((stamp.isZero() ? ros::Time::now() : stamp).toNSec()); }

}  // namespace

class PositionCommandAdapterNodelet : public nodelet::Nodelet {
 public:
  ~PositionCommandAdapterNodelet() override {
    // Every callback uses the executor: none may run once it is gone (shutdown waits for a running one).
    tick_timer_.stop();
    image_sub_.shutdown();
    command_sub_.shutdown();
    joints_sub_.shutdown();
    info_sub_.shutdown();
  }

 private:
  void onInit() override;
  void onJoints(const sensor_msgs::JointStateConstPtr& msg);
  void onImage(const sensor_msgs::ImageConstPtr& msg);
  /// Publishes what the executor decided, in order; under mutex_.
  void flush();
  static double now() { return ros::WallTime::now().toSec(); }

  // Subscriptions
  ros::Subscriber command_sub_, joints_sub_, info_sub_;
  std::unique_ptr<image_transport::ImageTransport> it_;
  image_transport::Subscriber image_sub_;

  // Publications
  ros::Publisher target_pub_, step_pub_, image_pub_, info_pub_;
  ros::WallTimer tick_timer_;

  // Processing state
  std::mutex mutex_;
  arm_interface::ArmInterfaceConfig config_;
  std::unique_ptr<arm_interface::StepExecutor<CameraFrame>> executor_;
  sensor_msgs::CameraInfoConstPtr info_;
};

void PositionCommandAdapterNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  std::string transport = "raw";
  try {
    ParamReader p = ParamReader::fromNodeHandle(pnh);
    ParamReader arm = p.child("arm");
    if (!p.has("joint_names")) throw ParamError(p.fullName("joint_names") + ": required, the arm's joints in command order");
    if (!arm.has("q_min") || !arm.has("q_max")) {
      throw ParamError(arm.fullName("q_min") + " and q_max: required, the arm's joint limits [rad] (config/real_arm.yaml)");
    }
    p.get("joint_names", config_.joint_names);
    arm.get("q_min", config_.q_min);
    arm.get("q_max", config_.q_max);
    arm.rejectUnknown();
    p.get("position_tolerance", config_.position_tolerance);
    p.get("still_threshold", config_.still_threshold);
    p.get("settle_time", config_.settle_time);
    p.get("timeout", config_.timeout);
    p.get("frame_timeout", config_.frame_timeout);
    p.get("image_transport", transport);
    checkImageTransport(nh, transport, p.fullName("image_transport"));
    p.rejectUnknown();
    try {
      config_.validate();
    } catch (const ConfigError& e) {
      const bool limit = e.parameter() == "q_min" || e.parameter() == "q_max";
      throw ParamError((limit ? arm.fullName(e.parameter()) : p.fullName(e.parameter())) + ": " +
                       std::string(e.what()).substr(e.parameter().size() + 2));
    }
  } catch (const std::exception& e) {
    NODELET_FATAL("invalid parameter %s", e.what());
    throw;
  }
  executor_ = std::make_unique<arm_interface::StepExecutor<CameraFrame>>(config_);

  target_pub_ = nh.advertise<std_msgs::Float64MultiArray>("position_command", 10);
  step_pub_ = nh.advertise<StepResult>("arm/step", 20);
  image_pub_ = nh.advertise<sensor_msgs::Image>("stereo/left/image_raw", 2);
  info_pub_ = nh.advertise<sensor_msgs::CameraInfo>("stereo/left/camera_info", 2);
  info_sub_ = nh.subscribe<sensor_msgs::CameraInfo>("camera/camera_info", 1, [this](const sensor_msgs::CameraInfoConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    info_ = m;
  });
  joints_sub_ = nh.subscribe("joint_states", 20, &PositionCommandAdapterNodelet::onJoints, this);
  command_sub_ = nh.subscribe<MotorCommand>("arm/command", 20, [this](const MotorCommandConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    executor_->addCommand(toArmCommand(*m), now());
    flush();
  });
  it_ = std::make_unique<image_transport::ImageTransport>(nh);
  // Resolved here: image_transport appends /compressed etc. to the name it is given, past the remapping.
  image_sub_ = it_->subscribe(nh.resolveName("camera/image"), 4, &PositionCommandAdapterNodelet::onImage, this,
                              image_transport::TransportHints(transport, ros::TransportHints(), pnh));
  tick_timer_ = nh.createWallTimer(ros::WallDuration(0.05), [this](const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    executor_->tick(now());
    flush();
  });
  NODELET_INFO("position command adapter ready: %zu joints, targets on %s, joint states from %s, images from %s (%s); "
               "reached within %.4f rad, stopped after %.2f s still, timeout %.1f s",
               config_.joint_names.size(), target_pub_.getTopic().c_str(), joints_sub_.getTopic().c_str(),
               image_sub_.getTopic().c_str(), transport.c_str(), config_.position_tolerance, config_.settle_time,
               config_.timeout);
}

void PositionCommandAdapterNodelet::onJoints(const sensor_msgs::JointStateConstPtr& msg) {
  // Several drivers may share joint_states (an arm, a gripper): a message with none of our joints is not ours.
  const bool ours = std::any_of(config_.joint_names.begin(), config_.joint_names.end(), [&](const std::string& j) {
    return std::find(msg->name.begin(), msg->name.end(), j) != msg->name.end();
  });
  if (!ours) return;
  std::string error;
  const std::optional<std::vector<double>> q = arm_interface::orderJoints(msg->name, msg->position, config_.joint_names, error);
  if (!q) {
    NODELET_WARN_THROTTLE(2.0, "joint state on %s refused: %s", joints_sub_.getTopic().c_str(), error.c_str());
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  executor_->addJoints(*q, stampOrNow(msg->header.stamp), now());
  flush();
}

void PositionCommandAdapterNodelet::onImage(const sensor_msgs::ImageConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!info_) NODELET_WARN_THROTTLE(5.0, "no camera_info on %s yet: images go out without one", info_sub_.getTopic().c_str());
  executor_->addFrame(stampOrNow(msg->header.stamp), std::make_shared<CameraFrame>(CameraFrame{msg, info_}), now());
  flush();
}

void PositionCommandAdapterNodelet::flush() {
  for (const std::vector<double>& target : executor_->takeTargets()) {
    target_pub_.publish(std_msgs::Float64MultiArrayConstPtr(toPositionCommand(target)));
  }
  for (const auto& a : executor_->takeAnswers()) {
    std_msgs::Header header;
    header.stamp.fromNSec(static_cast<std::uint64_t>(a.stamp_ns));
    if (a.frame) {
      header = a.frame->image->header;
      header.stamp.fromNSec(static_cast<std::uint64_t>(a.stamp_ns));  // a zero stamp became the arrival time
      sensor_msgs::ImageConstPtr image = a.frame->image;
      if (image->header.stamp != header.stamp) {
        sensor_msgs::ImagePtr restamped = boost::make_shared<sensor_msgs::Image>(*image);
        restamped->header.stamp = header.stamp;
        image = restamped;
      }
      image_pub_.publish(image);
      if (a.frame->info) {
        sensor_msgs::CameraInfoPtr info = boost::make_shared<sensor_msgs::CameraInfo>(*a.frame->info);
        info->header = header;
        info_pub_.publish(sensor_msgs::CameraInfoConstPtr(info));
      }
    }
    if (!a.step.accepted) NODELET_WARN_THROTTLE(1.0, "command %u refused: %s", a.step.id, a.step.reason.c_str());
    else if (!a.step.reason.empty()) NODELET_INFO_THROTTLE(1.0, "command %u: %s", a.step.id, a.step.reason.c_str());
    step_pub_.publish(StepResultConstPtr(toStepResult(a.step, header)));
  }
}

}  // namespace visual_collision_learning

PLUGINLIB_EXPORT_CLASS(visual_collision_learning::PositionCommandAdapterNodelet, nodelet::Nodelet)

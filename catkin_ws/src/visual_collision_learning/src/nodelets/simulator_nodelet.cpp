// Thin ROS face of sim::Simulator: commands in, stereo images, depth, joint states, tf, markers and
// (for the evaluator only) ground truth out. Every message is published as a shared pointer so that
// nodelets in the same manager receive it without serialisation or copy.
#include "param_reader.h"
#include "scene_params.h"
#include "sim_conversions.h"

#include "visual_collision_learning/MotorCommand.h"
#include "visual_collision_learning/SetObstacles.h"
#include "visual_collision_learning/StepResult.h"
#include "visual_collision_learning/sim/simulator.h"

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/image_encodings.h>
#include <std_msgs/UInt64MultiArray.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <deque>
#include <memory>
#include <mutex>

namespace visual_collision_learning {

class SimulatorNodelet : public nodelet::Nodelet {
 private:
  void onInit() override;
  void onCommand(const MotorCommand::ConstPtr& command);
  bool onSetObstacles(SetObstacles::Request& request, SetObstacles::Response& response);
  void publishFrame(const ros::Time& stamp);
  void publishGroundTruth(const ros::Time& stamp, std::uint32_t id, const sim::StepOutcome* outcome);
  void publishMarkers(const ros::Time& stamp);

  ros::Subscriber command_sub_;
  ros::ServiceServer set_obstacles_srv_;
  ros::Publisher left_image_pub_, right_image_pub_, left_info_pub_, right_info_pub_, depth_pub_;
  ros::Publisher joint_state_pub_, step_pub_, labels_pub_, truth_pub_, markers_pub_, address_pub_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_;
  std::unique_ptr<tf2_ros::StaticTransformBroadcaster> static_tf_;
  ros::WallTimer initial_frame_timer_;

  // Processing state
  std::mutex mutex_;  // one command at a time: the simulator and its OSMesa context are single-threaded
  std::unique_ptr<sim::Simulator> sim_;
  std::string world_frame_ = "world", left_frame_ = "stereo_left_optical", right_frame_ = "stereo_right_optical";
  bool publish_ground_truth_ = true;
  bool report_addresses_ = false;
  // With report_message_addresses, the last few images stay alive so that a copy made by a subscriber
  // can never be allocated at the address of an original (which would fake a zero-copy hit).
  std::deque<sensor_msgs::ImageConstPtr> recent_images_;
};

void SimulatorNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();

  sim::SceneConfig config;
  try {
    ParamReader params = ParamReader::fromNodeHandle(pnh);
    params.get("world_frame", world_frame_);
    params.get("publish_ground_truth", publish_ground_truth_);
    params.get("report_message_addresses", report_addresses_);
    config = readScene(params);
    params.rejectUnknown();
    sim_ = std::make_unique<sim::Simulator>(config);
  } catch (const std::exception& e) {
    // Throwing from onInit makes the manager refuse the load and carry on; nothing is left registered.
    NODELET_FATAL("invalid parameter %s", e.what());
    throw;
  }

  left_image_pub_ = nh.advertise<sensor_msgs::Image>("stereo/left/image_raw", 2);
  right_image_pub_ = nh.advertise<sensor_msgs::Image>("stereo/right/image_raw", 2);
  left_info_pub_ = nh.advertise<sensor_msgs::CameraInfo>("stereo/left/camera_info", 2);
  right_info_pub_ = nh.advertise<sensor_msgs::CameraInfo>("stereo/right/camera_info", 2);
  depth_pub_ = nh.advertise<sensor_msgs::Image>("stereo/depth/image_raw", 2);
  joint_state_pub_ = nh.advertise<sensor_msgs::JointState>("joint_states", 10);
  step_pub_ = nh.advertise<StepResult>("arm/step", 20);
  markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  if (publish_ground_truth_) {
    labels_pub_ = nh.advertise<sensor_msgs::Image>("ground_truth/labels", 2);
    truth_pub_ = nh.advertise<GroundTruthState>("ground_truth/state", 20);
  }
  if (report_addresses_) address_pub_ = pnh.advertise<std_msgs::UInt64MultiArray>("message_addresses", 20);
  tf_ = std::make_unique<tf2_ros::TransformBroadcaster>();
  static_tf_ = std::make_unique<tf2_ros::StaticTransformBroadcaster>();

  const sim::StereoRig& rig = sim_->rig();
  const ros::Time now = ros::Time::now();
  Eigen::Isometry3d right_in_left = rig.left.world_from_optical.inverse() * rig.right.world_from_optical;
  static_tf_->sendTransform({toTransform(rig.left.world_from_optical, world_frame_, left_frame_, now),
                             toTransform(right_in_left, left_frame_, right_frame_, now)});

  command_sub_ = nh.subscribe("arm/command", 20, &SimulatorNodelet::onCommand, this);
  set_obstacles_srv_ = nh.advertiseService("sim/set_obstacles", &SimulatorNodelet::onSetObstacles, this);

  // A first frame shortly after start, so that rviz and image viewers show the scene before any command.
  initial_frame_timer_ = nh.createWallTimer(ros::WallDuration(0.5), [this](const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::Time stamp = ros::Time::now();
    publishFrame(stamp);
    publishGroundTruth(stamp, 0, nullptr);
    publishMarkers(stamp);
  }, true);
  NODELET_INFO("simulator ready: %dx%d stereo, baseline %.3f m, %zu obstacle(s), q = (%.3f, %.3f) rad",
               config.camera.width, config.camera.height, config.camera.baseline, sim_->obstacles().size(),
               sim_->q()[0], sim_->q()[1]);
}

void SimulatorNodelet::publishFrame(const ros::Time& stamp) {
  std_msgs::Header header;
  header.stamp = stamp;
  header.frame_id = left_frame_;
  RenderedFrame f = frameMessages(*sim_, header);
  const sensor_msgs::ImagePtr left = f.left, depth = f.depth;
  // The left camera first: SIFT starts on it while the right one is drawn (the closed loop waits for SIFT).
  sim_->renderLeft(f.views);
  left_info_pub_.publish(sensor_msgs::CameraInfoConstPtr(toCameraInfo(sim_->rig(), header, false)));
  left_image_pub_.publish(sensor_msgs::ImageConstPtr(left));
  sim_->renderRight(f.views);
  tf_->sendTransform(armTransforms(sim_->poses(), world_frame_, stamp));

  right_image_pub_.publish(sensor_msgs::ImageConstPtr(f.right));
  right_info_pub_.publish(sensor_msgs::CameraInfoConstPtr(toCameraInfo(sim_->rig(), header, true)));
  depth_pub_.publish(sensor_msgs::ImageConstPtr(depth));
  if (publish_ground_truth_) labels_pub_.publish(sensor_msgs::ImageConstPtr(f.labels));
  joint_state_pub_.publish(sensor_msgs::JointStateConstPtr(toJointState(sim_->q(), stamp)));
  if (report_addresses_) {
    // Diagnostic for the zero-copy test: where the published images live in this process.
    std_msgs::UInt64MultiArrayPtr a = boost::make_shared<std_msgs::UInt64MultiArray>();
    a->data = {reinterpret_cast<std::uint64_t>(left.get()), reinterpret_cast<std::uint64_t>(depth.get())};
    address_pub_.publish(std_msgs::UInt64MultiArrayConstPtr(a));
    recent_images_.push_back(left);
    recent_images_.push_back(depth);
    while (recent_images_.size() > 8) recent_images_.pop_front();
  }
}

void SimulatorNodelet::publishGroundTruth(const ros::Time& stamp, std::uint32_t id, const sim::StepOutcome* outcome) {
  if (!publish_ground_truth_) return;
  std_msgs::Header header;
  header.stamp = stamp;
  header.frame_id = world_frame_;
  truth_pub_.publish(GroundTruthStateConstPtr(toGroundTruth(*sim_, header, id, outcome)));
}

void SimulatorNodelet::publishMarkers(const ros::Time& stamp) {
  markers_pub_.publish(visualization_msgs::MarkerArrayConstPtr(toSceneMarkers(*sim_, world_frame_, stamp)));
}

void SimulatorNodelet::onCommand(const MotorCommand::ConstPtr& command) {
  std::lock_guard<std::mutex> lock(mutex_);
  const sim::StepOutcome outcome = stepFromMessage(*sim_, *command);
  if (!outcome.accepted) NODELET_WARN_THROTTLE(1.0, "command %u refused: %s", command->id, outcome.reason.c_str());

  const ros::Time stamp = ros::Time::now();
  publishFrame(stamp);
  publishGroundTruth(stamp, command->id, &outcome);
  publishMarkers(stamp);
  std_msgs::Header header;
  header.stamp = stamp;
  header.frame_id = left_frame_;
  StepResultPtr result = toStepResult(command->id, header, outcome);
  step_pub_.publish(StepResultConstPtr(result));
}

bool SimulatorNodelet::onSetObstacles(SetObstacles::Request& request, SetObstacles::Response& response) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<sim::Box> boxes;
  for (std::size_t i = 0; i < request.obstacles.size(); ++i) {
    boxes.push_back(boxFromMsg(request.obstacles[i]));
    if (boxes.back().name.empty()) boxes.back().name = "obstacle" + std::to_string(i);
  }
  response.success = sim_->setObstacles(boxes, &response.message);
  if (!response.success) {  // nothing changed: no new frame either (a frame without a command would pair with none)
    NODELET_WARN_THROTTLE(1.0, "%s: sim/set_obstacles refused: %s", getName().c_str(), response.message.c_str());
    return true;
  }
  const ros::Time stamp = ros::Time::now();
  publishFrame(stamp);
  publishMarkers(stamp);
  return true;
}

}  // namespace visual_collision_learning

PLUGINLIB_EXPORT_CLASS(visual_collision_learning::SimulatorNodelet, nodelet::Nodelet)

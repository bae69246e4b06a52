#pragma once

// Messages of the Simulator nodelet made from sim:: core types: images over the render buffers, camera
// info in the ROS stereo convention, tf, ground truth and rviz markers.

#include "visual_collision_learning/GroundTruthState.h"
#include "visual_collision_learning/MotorCommand.h"
#include "visual_collision_learning/StepResult.h"
#include "visual_collision_learning/sim/simulator.h"

#include <geometry_msgs/TransformStamped.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <visualization_msgs/MarkerArray.h>

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace visual_collision_learning {

/// An image message of the given size and encoding with its buffer allocated (not initialised).
sensor_msgs::ImagePtr makeImage(const std_msgs::Header& header, int width, int height, const std::string& encoding,
                                int bytes_per_pixel);
/// The message's buffer as a cv::Mat of `type`, no copy: the renderer writes straight into the message.
cv::Mat wrapImage(sensor_msgs::Image& image, int type);

geometry_msgs::TransformStamped toTransform(const Eigen::Isometry3d& pose, const std::string& parent,
                                            const std::string& child, const ros::Time& stamp);
/// The arm's tf tree at `poses`: world -> link1 -> link2 -> tool (REP 105 names below the world frame).
std::vector<geometry_msgs::TransformStamped> armTransforms(const sim::ArmPoses& poses, const std::string& world_frame,
                                                           const ros::Time& stamp);
/// The joint readings as a driver publishes them: joint1, joint2 [rad].
sensor_msgs::JointStatePtr toJointState(const sim::JointVector& q, const ros::Time& stamp);

/// The left or right camera's info: plumb_bob without distortion; the right P carries Tx = -fx * baseline,
/// the ROS stereo convention (stereo_image_proc computes correct disparity from it).
sensor_msgs::CameraInfoPtr toCameraInfo(const sim::StereoRig& rig, const std_msgs::Header& header, bool right);

/// The messages of one frame, left and right rgb8, depth 32FC1 [m], labels mono8, with the simulator's views of
/// their buffers (it draws straight into them: no copy).
struct RenderedFrame {
  sensor_msgs::ImagePtr left, right, depth, labels;
  sim::StereoFrame views;
};
/// Allocates the messages of a frame, stamped by `header`, for Simulator::renderLeft / renderRight on `views`.
RenderedFrame frameMessages(const sim::Simulator& simulator, const std_msgs::Header& header);

/// Runs one MotorCommand; an unknown mode is refused (nothing moves) as the core refuses bad values.
sim::StepOutcome stepFromMessage(sim::Simulator& simulator, const MotorCommand& command);

/// The arm's answer: what a real arm's driver can report. Contact stays out of it (it is ground truth).
StepResultPtr toStepResult(std::uint32_t id, const std_msgs::Header& header, const sim::StepOutcome& outcome);

/// The ground truth of the simulator's present state; `outcome` (may be null) says whether the command
/// that led to it was blocked and where.
GroundTruthStatePtr toGroundTruth(const sim::Simulator& simulator, const std_msgs::Header& header, std::uint32_t id,
                                  const sim::StepOutcome* outcome);

/// The links and obstacles as cubes in `frame`, after a DELETEALL.
visualization_msgs::MarkerArrayPtr toSceneMarkers(const sim::Simulator& simulator, const std::string& frame,
                                                  const ros::Time& stamp);

}  // namespace visual_collision_learning

#include "sim_conversions.h"

#include "scene_params.h"

#include <sensor_msgs/image_encodings.h>

namespace visual_collision_learning {

sensor_msgs::ImagePtr makeImage(const std_msgs::Header& header, int width, int height, const std::string& encoding,
                                int bytes_per_pixel) {
  sensor_msgs::ImagePtr image = boost::make_shared<sensor_msgs::Image>();
  image->header = header;
  image->width = width;
  image->height = height;
  image->encoding = encoding;
  image->is_bigendian = 0;
  image->step = width * bytes_per_pixel;
  image->data.resize(static_cast<std::size_t>(image->step) * height);
  return image;
}

cv::Mat wrapImage(sensor_msgs::Image& image, int type) {
  return cv::Mat(image.height, image.width, type, image.data.data(), image.step);
}

geometry_msgs::TransformStamped toTransform(const Eigen::Isometry3d& pose, const std::string& parent,
                                            const std::string& child, const ros::Time& stamp) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  const geometry_msgs::Pose p = poseToMsg(pose);
  t.transform.translation.x = p.position.x;
  t.transform.translation.y = p.position.y;
  t.transform.translation.z = p.position.z;
  t.transform.rotation = p.orientation;
  return t;
}

std::vector<geometry_msgs::TransformStamped> armTransforms(const sim::ArmPoses& poses, const std::string& world_frame,
                                                           const ros::Time& stamp) {
  return {toTransform(poses.link1, world_frame, "link1", stamp),
          toTransform(poses.link1.inverse() * poses.link2, "link1", "link2", stamp),
          toTransform(poses.link2.inverse() * poses.tool, "link2", "tool", stamp)};
}

sensor_msgs::JointStatePtr toJointState(const sim::JointVector& q, const ros::Time& stamp) {
  sensor_msgs::JointStatePtr joints = boost::make_shared<sensor_msgs::JointState>();
  joints->header.stamp = stamp;
  joints->name = {"joint1", "joint2"};
  joints->position = {q[0], q[1]};
  return joints;
}

sensor_msgs::CameraInfoPtr toCameraInfo(const sim::StereoRig& rig, const std_msgs::Header& header, bool right) {
  const sim::PinholeCamera& c = rig.left;
  sensor_msgs::CameraInfoPtr info = boost::make_shared<sensor_msgs::CameraInfo>();
  info->header = header;
  info->width = c.width;
  info->height = c.height;
  info->distortion_model = "plumb_bob";
  info->D.assign(5, 0.0);
  info->K = {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1};
  info->R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info->P = {c.fx, 0, c.cx, right ? -c.fx * rig.baseline : 0.0, 0, c.fy, c.cy, 0, 0, 0, 1, 0};
  return info;
}

RenderedFrame frameMessages(const sim::Simulator& simulator, const std_msgs::Header& header) {
  const int w = simulator.rig().left.width, h = simulator.rig().left.height;
  RenderedFrame f;
  f.left = makeImage(header, w, h, sensor_msgs::image_encodings::RGB8, 3);
  f.right = makeImage(header, w, h, sensor_msgs::image_encodings::RGB8, 3);
  f.depth = makeImage(header, w, h, sensor_msgs::image_encodings::TYPE_32FC1, 4);
  f.labels = makeImage(header, w, h, sensor_msgs::image_encodings::MONO8, 1);
  f.views.left_rgb = wrapImage(*f.left, CV_8UC3);
  f.views.right_rgb = wrapImage(*f.right, CV_8UC3);
  f.views.depth = wrapImage(*f.depth, CV_32FC1);
  f.views.labels = wrapImage(*f.labels, CV_8UC1);
  return f;
}

sim::StepOutcome stepFromMessage(sim::Simulator& simulator, const MotorCommand& command) {
  if (command.mode != MotorCommand::RELATIVE && command.mode != MotorCommand::ABSOLUTE) {
    sim::StepOutcome refused;
    refused.q_before = refused.q_after = simulator.q();
    refused.reason = "unknown mode " + std::to_string(command.mode) + " (0 RELATIVE, 1 ABSOLUTE)";
    return refused;
  }
  sim::Command c;
  c.q = command.q;
  c.mode = command.mode == MotorCommand::RELATIVE ? sim::Command::Mode::kRelative : sim::Command::Mode::kAbsolute;
  return simulator.step(c);
}

StepResultPtr toStepResult(std::uint32_t id, const std_msgs::Header& header, const sim::StepOutcome& outcome) {
  StepResultPtr result = boost::make_shared<StepResult>();
  result->header = header;
  result->id = id;
  result->accepted = outcome.accepted;
  result->clamped = outcome.clamped;
  result->reason = outcome.reason;  // refusal or clamping only
  result->q_before = {outcome.q_before[0], outcome.q_before[1]};
  result->q_after = {outcome.q_after[0], outcome.q_after[1]};
  result->dq_commanded = {outcome.dq_commanded[0], outcome.dq_commanded[1]};
  return result;
}

GroundTruthStatePtr toGroundTruth(const sim::Simulator& simulator, const std_msgs::Header& header, std::uint32_t id,
                                  const sim::StepOutcome* outcome) {
  GroundTruthStatePtr s = boost::make_shared<GroundTruthState>();
  s->header = header;
  s->id = id;
  if (outcome && outcome->blocked) {
    s->blocked = true;
    s->stopped_at_contact = outcome->stopped_at_contact;
    s->contact_point.x = outcome->contact.point.x();
    s->contact_point.y = outcome->contact.point.y();
    s->contact_point.z = outcome->contact.point.z();
    s->contact_link = outcome->contact.link == 0 ? "link1" : "link2";
    s->contact_obstacle = simulator.obstacles()[outcome->contact.obstacle].name;
  }
  s->q = {simulator.q()[0], simulator.q()[1]};
  for (const sim::Box& box : simulator.obstacles()) s->obstacle_names.push_back(box.name);
  s->obstacle_distances = simulator.obstacleDistances();
  const sim::ArmPoses poses = simulator.poses();
  s->link1_pose = poseToMsg(poses.link1);
  s->link2_pose = poseToMsg(poses.link2);
  s->tool_pose = poseToMsg(poses.tool);
  s->left_camera_pose = poseToMsg(simulator.rig().left.world_from_optical);
  s->right_camera_pose = poseToMsg(simulator.rig().right.world_from_optical);
  return s;
}

visualization_msgs::MarkerArrayPtr toSceneMarkers(const sim::Simulator& simulator, const std::string& frame,
                                                  const ros::Time& stamp) {
  visualization_msgs::MarkerArrayPtr array = boost::make_shared<visualization_msgs::MarkerArray>();
  visualization_msgs::Marker clear;
  clear.action = visualization_msgs::Marker::DELETEALL;
  array->markers.push_back(clear);
  auto cube = [&](const std::string& ns, int id, const Eigen::Isometry3d& pose, const Eigen::Vector3d& size,
                  float r, float g, float b) {
    visualization_msgs::Marker m;
    m.header.stamp = stamp;
    m.header.frame_id = frame;
    m.ns = ns;
    m.id = id;
    m.type = visualization_msgs::Marker::CUBE;
    m.action = visualization_msgs::Marker::ADD;
    m.pose = poseToMsg(pose);
    m.scale.x = size.x();
    m.scale.y = size.y();
    m.scale.z = size.z();
    m.color.r = r;
    m.color.g = g;
    m.color.b = b;
    m.color.a = 0.9f;
    array->markers.push_back(m);
  };
  const sim::ArmKinematics kinematics(simulator.config().arm);
  for (int i = 0; i < 2; ++i) {
    cube("links", i, kinematics.linkBoxPose(simulator.q(), i), kinematics.linkBoxSize(i), 0.2f, 0.4f + 0.3f * i, 0.9f);
  }
  const std::vector<sim::Box>& obstacles = simulator.obstacles();
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    cube("obstacles", static_cast<int>(i), obstacles[i].pose, obstacles[i].size, 0.9f, 0.3f, 0.2f);
  }
  return array;
}

}  // namespace visual_collision_learning

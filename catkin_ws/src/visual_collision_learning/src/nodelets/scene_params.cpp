#include "scene_params.h"

#include <cmath>

namespace visual_collision_learning {
namespace {

sim::Box readBox(ParamReader& p, std::size_t index) {
  sim::Box box;
  box.name = "obstacle" + std::to_string(index);
  p.get("name", box.name);
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  p.get("position", position);
  double yaw = 0.0;  // boxes stand on the table: a rotation about z is all a scene file needs
  p.get("yaw", yaw);
  p.get("size", box.size);
  p.rejectUnknown();
  box.pose = Eigen::Isometry3d::Identity();
  box.pose.translation() = position;
  if (std::isfinite(yaw)) box.pose.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  else box.pose.linear() = Eigen::Matrix3d::Constant(std::nan(""));  // validate() names it
  return box;
}

}  // namespace

sim::SceneConfig readScene(ParamReader& params) {
  sim::SceneConfig c;
  ParamReader arm = params.child("arm");
  arm.get("link_length", c.arm.link_length);
  arm.get("link_width", c.arm.link_width);
  arm.get("link_thickness", c.arm.link_thickness);
  arm.get("q_min", c.arm.q_min);
  arm.get("q_max", c.arm.q_max);
  arm.get("q_start", c.arm.q_start);
  arm.get("base_size", c.arm.base_size);
  arm.rejectUnknown();

  ParamReader cam = params.child("camera");
  cam.get("width", c.camera.width);
  cam.get("height", c.camera.height);
  cam.get("fx", c.camera.fx);
  cam.get("fy", c.camera.fy);
  cam.get("cx", c.camera.cx);
  cam.get("cy", c.camera.cy);
  cam.get("position", c.camera.position);
  cam.get("look_at", c.camera.look_at);
  cam.get("up", c.camera.up);
  cam.get("baseline", c.camera.baseline);
  cam.get("near_clip", c.camera.near_clip);
  cam.get("far_clip", c.camera.far_clip);
  cam.rejectUnknown();

  ParamReader bg = params.child("background");
  bg.get("size_x", c.background.size_x);
  bg.get("size_y", c.background.size_y);
  bg.get("center_x", c.background.center_x);
  bg.get("center_y", c.background.center_y);
  bg.get("z", c.background.z);
  bg.rejectUnknown();

  std::vector<ParamReader> obstacles = params.list("obstacles");
  for (std::size_t i = 0; i < obstacles.size(); ++i) c.obstacles.push_back(readBox(obstacles[i], i));

  ParamReader box = params.child("test_box");
  box.get("size", c.test_box.size);
  box.get("yaw", c.test_box.yaw);
  std::array<double, 2> place_a{{c.test_box.place_a[0], c.test_box.place_a[1]}}, place_b{{c.test_box.place_b[0], c.test_box.place_b[1]}};
  box.get("place_a", place_a);
  box.get("place_b", place_b);
  c.test_box.place_a = Eigen::Vector2d(place_a[0], place_a[1]);
  c.test_box.place_b = Eigen::Vector2d(place_b[0], place_b[1]);
  box.get("along", c.test_box.along);
  box.get("gap", c.test_box.gap);
  box.rejectUnknown();

  ParamReader textures = params.child("textures");
  std::string arm_texture = "confetti", obstacle_texture = "own";
  textures.get("arm", arm_texture);
  textures.get("obstacles", obstacle_texture);
  textures.rejectUnknown();
  if (arm_texture != "confetti" && arm_texture != "sparse") {
    throw ParamError(textures.fullName("arm") + ": must be confetti or sparse, got '" + arm_texture + "'");
  }
  if (obstacle_texture != "own" && obstacle_texture != "like_arm") {
    throw ParamError(textures.fullName("obstacles") + ": must be own or like_arm, got '" + obstacle_texture + "'");
  }
  c.arm_texture = arm_texture == "sparse" ? sim::ArmTexture::kSparse : sim::ArmTexture::kConfetti;
  c.obstacle_texture = obstacle_texture == "like_arm" ? sim::ObstacleTexture::kLikeArm : sim::ObstacleTexture::kOwn;

  ParamReader sim = params.child("simulation");
  sim.get("max_substep", c.max_substep);
  sim.get("stop_at_contact", c.stop_at_contact);
  sim.get("pixel_noise_stddev", c.pixel_noise_stddev);
  sim.get("noise_seed", c.noise_seed);
  sim.get("texture_seed", c.texture_seed);
  sim.get("texels_per_metre", c.texels_per_metre);
  sim.rejectUnknown();
  return c;
}

geometry_msgs::Pose poseToMsg(const Eigen::Isometry3d& pose) {
  geometry_msgs::Pose msg;
  const Eigen::Quaterniond q(pose.linear());
  msg.position.x = pose.translation().x();
  msg.position.y = pose.translation().y();
  msg.position.z = pose.translation().z();
  msg.orientation.x = q.x();
  msg.orientation.y = q.y();
  msg.orientation.z = q.z();
  msg.orientation.w = q.w();
  return msg;
}

Eigen::Isometry3d poseFromMsg(const geometry_msgs::Pose& msg) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(msg.position.x, msg.position.y, msg.position.z);
  const Eigen::Quaterniond q(msg.orientation.w, msg.orientation.x, msg.orientation.y, msg.orientation.z);
  const double norm = q.norm();
  // A zero quaternion (an unset orientation) means "no rotation"; any other must be unit length.
  if (norm == 0.0) return pose;
  if (!std::isfinite(norm) || std::abs(norm - 1.0) > 1e-3) {
    pose.linear() = Eigen::Matrix3d::Constant(std::nan(""));  // validateBox() reports it
    return pose;
  }
  pose.linear() = q.normalized().toRotationMatrix();
  return pose;
}

sim::Box boxFromMsg(const Obstacle& msg) {
  sim::Box box;
  box.name = msg.name;
  box.pose = poseFromMsg(msg.pose);
  box.size = Eigen::Vector3d(msg.size.x, msg.size.y, msg.size.z);
  return box;
}

Obstacle boxToMsg(const sim::Box& box) {
  Obstacle msg;
  msg.name = box.name;
  msg.pose = poseToMsg(box.pose);
  msg.size.x = box.size.x();
  msg.size.y = box.size.y();
  msg.size.z = box.size.z();
  return msg;
}

}  // namespace visual_collision_learning

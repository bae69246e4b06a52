#include "visual_collision_learning/sim/scene_config.h"

#include "visual_collision_learning/sim/arm_kinematics.h"
#include "visual_collision_learning/sim/pinhole_camera.h"

#include <cmath>
#include <sstream>

namespace visual_collision_learning {
namespace sim {
namespace {

std::string indexed(const std::string& name, int i) { return name + "[" + std::to_string(i) + "]"; }

void requireFinite(double value, const std::string& name) {
  if (!std::isfinite(value)) throw ConfigError(name, "must be a finite number");
}

void requirePositive(double value, const std::string& name) {
  requireFinite(value, name);
  if (value <= 0.0) throw ConfigError(name, "must be > 0, got " + std::to_string(value));
}

void requireFinite(const Eigen::Vector3d& v, const std::string& name) {
  for (int i = 0; i < 3; ++i) requireFinite(v[i], indexed(name, i));
}

}  // namespace

void validateBox(const Box& box, const std::string& parameter, double floor_z) {
  for (int i = 0; i < 3; ++i) requirePositive(box.size[i], parameter + ".size" + "[" + std::to_string(i) + "]");
  requireFinite(Eigen::Vector3d(box.pose.translation()), parameter + ".position");
  const Eigen::Matrix3d r = box.pose.linear();
  if (!r.allFinite() || std::abs(r.determinant() - 1.0) > 1e-6 ||
      !(r.transpose() * r).isApprox(Eigen::Matrix3d::Identity(), 1e-6)) {
    throw ConfigError(parameter + ".orientation", "must be a unit quaternion (a rotation)");
  }
  // Boxes stand on the table: the renderer draws the table behind everything else.
  const Eigen::Vector3d half = 0.5 * box.size;
  const double lowest = box.pose.translation().z() - (r.row(2).cwiseAbs() * half)(0);
  if (lowest < floor_z - 1e-9) {
    throw ConfigError(parameter + ".position", "reaches below the table (lowest point z = " + std::to_string(lowest) +
                                                   " m, background.z = " + std::to_string(floor_z) + " m)");
  }
}

void validate(const SceneConfig& config) {
  const ArmConfig& arm = config.arm;
  for (int i = 0; i < 2; ++i) {
    requirePositive(arm.link_length[i], indexed("arm.link_length", i));
    requirePositive(arm.link_width[i], indexed("arm.link_width", i));
    requirePositive(arm.link_thickness[i], indexed("arm.link_thickness", i));
    requireFinite(arm.q_min[i], indexed("arm.q_min", i));
    requireFinite(arm.q_max[i], indexed("arm.q_max", i));
    requireFinite(arm.q_start[i], indexed("arm.q_start", i));
    if (!(arm.q_min[i] < arm.q_max[i])) {
      throw ConfigError(indexed("arm.q_max", i), "joint range is empty (q_max must be > q_min)");
    }
    if (arm.q_max[i] - arm.q_min[i] > 2.0 * M_PI) {
      throw ConfigError(indexed("arm.q_max", i), "joint range wider than one turn");
    }
    if (arm.q_start[i] < arm.q_min[i] || arm.q_start[i] > arm.q_max[i]) {
      throw ConfigError(indexed("arm.q_start", i), "start posture outside [q_min, q_max]");
    }
  }
  requirePositive(arm.base_size, "arm.base_size");

  const CameraConfig& cam = config.camera;
  if (cam.width < 16 || cam.width > 8192) throw ConfigError("camera.width", "must be in [16, 8192] px");
  if (cam.height < 16 || cam.height > 8192) throw ConfigError("camera.height", "must be in [16, 8192] px");
  requirePositive(cam.fx, "camera.fx");
  requirePositive(cam.fy, "camera.fy");
  requireFinite(cam.cx, "camera.cx");
  requireFinite(cam.cy, "camera.cy");
  if (cam.cx < 0 || cam.cx > cam.width - 1) throw ConfigError("camera.cx", "principal point outside the image");
  if (cam.cy < 0 || cam.cy > cam.height - 1) throw ConfigError("camera.cy", "principal point outside the image");
  requireFinite(cam.position, "camera.position");
  requireFinite(cam.look_at, "camera.look_at");
  requireFinite(cam.up, "camera.up");
  requirePositive(cam.baseline, "camera.baseline");
  requirePositive(cam.near_clip, "camera.near_clip");
  requirePositive(cam.far_clip, "camera.far_clip");
  if (cam.far_clip <= cam.near_clip) throw ConfigError("camera.far_clip", "must be > camera.near_clip");

  const BackgroundConfig& bg = config.background;
  requirePositive(bg.size_x, "background.size_x");
  requirePositive(bg.size_y, "background.size_y");
  requireFinite(bg.center_x, "background.center_x");
  requireFinite(bg.center_y, "background.center_y");
  requireFinite(bg.z, "background.z");
  const double lowest_link = -0.5 * arm.link_thickness[0];
  if (bg.z >= lowest_link) throw ConfigError("background.z", "must lie below the arm (< -link_thickness[0]/2)");

  for (std::size_t i = 0; i < config.obstacles.size(); ++i) {
    validateBox(config.obstacles[i], "obstacles[" + std::to_string(i) + "]", config.background.z);
  }
  if (config.obstacles.size() > 200) throw ConfigError("obstacles", "at most 200 obstacles");

  const TestBoxConfig& box = config.test_box;
  for (int i = 0; i < 3; ++i) requirePositive(box.size[i], indexed("test_box.size", i));
  requireFinite(box.yaw, "test_box.yaw");
  if (std::abs(box.yaw) > 0.5 * M_PI + 1e-9) throw ConfigError("test_box.yaw", "must be in [-pi/2, pi/2] rad");
  for (const auto& [name, place] : {std::make_pair("test_box.place_a", box.place_a),
                                    std::make_pair("test_box.place_b", box.place_b)}) {
    for (int i = 0; i < 2; ++i) {
      requireFinite(place[i], indexed(name, i));
      if (place[i] < 0 || place[i] > 1) throw ConfigError(indexed(name, i), "fractions of the joint range must be in [0, 1]");
    }
  }
  requirePositive(box.along, "test_box.along");
  if (box.along > 1) throw ConfigError("test_box.along", "must be in (0, 1] (a fraction of link 2's length)");
  requireFinite(box.gap, "test_box.gap");
  if (box.gap < 0 || box.gap >= 0.1) throw ConfigError("test_box.gap", "must be in [0, 0.1) m");

  requirePositive(config.max_substep, "max_substep");
  if (config.max_substep > 0.2) throw ConfigError("max_substep", "must be <= 0.2 rad so thin obstacles are not skipped");
  requireFinite(config.pixel_noise_stddev, "pixel_noise_stddev");
  if (config.pixel_noise_stddev < 0 || config.pixel_noise_stddev > 100) {
    throw ConfigError("pixel_noise_stddev", "must be in [0, 100]");
  }
  requirePositive(config.texels_per_metre, "texels_per_metre");
  if (config.texels_per_metre > 5000) throw ConfigError("texels_per_metre", "must be <= 5000");

  // The camera must see the arm over its whole range, or nothing downstream can learn.
  const StereoRig rig = makeStereoRig(cam);
  const ArmKinematics kinematics(arm);
  for (double a : {0.0, 0.5, 1.0}) {
    for (double b : {0.0, 0.5, 1.0}) {
      const JointVector q(arm.q_min[0] + a * (arm.q_max[0] - arm.q_min[0]),
                          arm.q_min[1] + b * (arm.q_max[1] - arm.q_min[1]));
      const ArmPoses poses = kinematics.poses(q);
      for (const Eigen::Vector3d& p : {Eigen::Vector3d(poses.link2.translation()),
                                       Eigen::Vector3d(poses.tool.translation())}) {
        for (const PinholeCamera* c : {&rig.left, &rig.right}) {
          if (!c->inImage(c->project(p))) {
            std::ostringstream s;
            s << "the " << (c == &rig.left ? "left" : "right") << " camera does not see the arm at q = (" << q[0]
              << ", " << q[1] << ") rad: move camera.position/look_at or lower the focal length";
            throw ConfigError("camera", s.str());
          }
        }
      }
    }
  }
}

}  // namespace sim
}  // namespace visual_collision_learning

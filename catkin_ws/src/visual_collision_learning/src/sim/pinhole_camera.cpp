#include "visual_collision_learning/sim/pinhole_camera.h"

namespace visual_collision_learning {
namespace sim {

Eigen::Vector3d PinholeCamera::project(const Eigen::Vector3d& world_point) const {
  const Eigen::Vector3d p = world_from_optical.inverse() * world_point;
  return Eigen::Vector3d(fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy, p.z());
}

Eigen::Vector3d PinholeCamera::backProject(double u, double v, double depth) const {
  const Eigen::Vector3d p((u - cx) / fx * depth, (v - cy) / fy * depth, depth);
  return world_from_optical * p;
}

bool PinholeCamera::inImage(const Eigen::Vector3d& pixel_and_depth) const {
  return pixel_and_depth.z() > near_clip && pixel_and_depth.z() < far_clip && pixel_and_depth.x() >= 0 &&
         pixel_and_depth.y() >= 0 && pixel_and_depth.x() <= width - 1 && pixel_and_depth.y() <= height - 1;
}

StereoRig makeStereoRig(const CameraConfig& config) {
  const Eigen::Vector3d z = config.look_at - config.position;
  if (z.norm() < 1e-9) throw ConfigError("camera.look_at", "must differ from camera.position");
  const Eigen::Vector3d zn = z.normalized();
  // Image up is -y of the optical frame.
  const Eigen::Vector3d x = zn.cross(config.up);
  if (x.norm() < 1e-6) throw ConfigError("camera.up", "must not be parallel to the viewing direction");
  const Eigen::Vector3d xn = x.normalized();
  const Eigen::Vector3d yn = zn.cross(xn);

  StereoRig rig;
  rig.baseline = config.baseline;
  PinholeCamera& left = rig.left;
  left.width = config.width;
  left.height = config.height;
  left.fx = config.fx;
  left.fy = config.fy;
  left.cx = config.cx;
  left.cy = config.cy;
  left.near_clip = config.near_clip;
  left.far_clip = config.far_clip;
  Eigen::Matrix3d r;
  r.col(0) = xn;
  r.col(1) = yn;
  r.col(2) = zn;
  left.world_from_optical = Eigen::Isometry3d::Identity();
  left.world_from_optical.linear() = r;
  left.world_from_optical.translation() = config.position;
  rig.right = left;
  rig.right.world_from_optical.translation() = config.position + config.baseline * xn;
  return rig;
}

}  // namespace sim
}  // namespace visual_collision_learning

#pragma once

#include "visual_collision_learning/sim/scene_config.h"

#include <Eigen/Geometry>

namespace visual_collision_learning {
namespace sim {

/// One pinhole camera: intrinsics and the pose of its optical frame (x right, y down, z forward) in world.
struct PinholeCamera {
  int width = 0;
  int height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double near_clip = 0.05, far_clip = 5.0;
  Eigen::Isometry3d world_from_optical = Eigen::Isometry3d::Identity();

  /// Pixel (u right, v down; pixel centres at integers) of a world point; z() is the depth [m].
  Eigen::Vector3d project(const Eigen::Vector3d& world_point) const;
  /// World point seen at pixel (u, v) at depth z [m].
  Eigen::Vector3d backProject(double u, double v, double depth) const;
  bool inImage(const Eigen::Vector3d& pixel_and_depth) const;
};

/// The stereo rig of a scene: left and right cameras (right = left shifted by the baseline along left x).
struct StereoRig {
  PinholeCamera left;
  PinholeCamera right;
  double baseline = 0.0;
};

/// Builds the rig from the config. Throws ConfigError if position, look_at and up do not define a frame.
StereoRig makeStereoRig(const CameraConfig& config);

}  // namespace sim
}  // namespace visual_collision_learning

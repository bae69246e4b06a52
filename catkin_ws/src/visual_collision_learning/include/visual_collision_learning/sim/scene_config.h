#pragma once

#include "visual_collision_learning/common/config_error.h"

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace visual_collision_learning {
namespace sim {

using ::visual_collision_learning::ConfigError;  // what() names the parameter

/// A box in the world frame (REP 103: metres, x forward, y left, z up).
struct Box {
  std::string name;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< box centre in world
  Eigen::Vector3d size = Eigen::Vector3d::Zero();          ///< edge lengths [m]
};

/// A planar 2-link arm: joint axes along +z of world, joint 1 at the origin, q = 0 along +x.
struct ArmConfig {
  std::array<double, 2> link_length{{0.30, 0.25}};     ///< joint-to-joint / joint-to-tip [m]
  std::array<double, 2> link_width{{0.06, 0.05}};        ///< across the link in the plane [m]
  std::array<double, 2> link_thickness{{0.03, 0.03}};  ///< along z [m]; link 2 rides on top of link 1
  std::array<double, 2> q_min{{0.0, 0.872664625997}};  ///< [rad], paper: 0 and 50 deg
  std::array<double, 2> q_max{{0.872664625997, 2.617993877991}};  ///< [rad], paper: 50 and 150 deg
  std::array<double, 2> q_start{{0.436332312999, 1.745329251994}};  ///< [rad], 25 and 100 deg
  double base_size = 0.09;  ///< edge of the square base under joint 1 [m]
};

/// Pinhole stereo rig. The left optical frame looks from `position` towards `look_at`;
/// the right camera sits `baseline` metres along the left optical x axis.
struct CameraConfig {
  int width = 640;
  int height = 480;
  double fx = 600.0;  ///< [px]
  double fy = 600.0;  ///< [px]
  double cx = 319.5;  ///< [px]
  double cy = 239.5;  ///< [px]
  Eigen::Vector3d position{0.12, 0.17, 0.85};  ///< left optical centre in world [m]
  Eigen::Vector3d look_at{0.12, 0.17, 0.0};    ///< a point on the optical axis [m]
  Eigen::Vector3d up{0.0, 1.0, 0.0};           ///< world direction that appears up in the image
  double baseline = 0.10;                      ///< [m], > 0
  double near_clip = 0.05;                     ///< [m]
  double far_clip = 5.0;                       ///< [m]
};

/// Textured plane under/behind the arm, parallel to the arm's plane.
struct BackgroundConfig {
  double size_x = 1.6;    ///< [m]
  double size_y = 1.2;    ///< [m]
  double center_x = 0.12; ///< [m]
  double center_y = 0.17; ///< [m]
  double z = -0.06;       ///< height of the plane [m], below the arm
};

/// How the arm's links are textured: `kConfetti`, dense marks all over (hundreds of SIFT keypoints per link), or
/// `kSparse`, a nearly plain surface with a few marks, as a real arm's plastic or metal (the paper's hand: ~30).
enum class ArmTexture { kConfetti, kSparse };
/// The obstacles' own warm palette, or `kLikeArm`: link 2's palette and marks, an obstacle SIFT can mistake for the arm.
enum class ObstacleTexture { kOwn, kLikeArm };

/// The box the experiment driver stands beside link 2 (collision learning at place A, then B; avoidance at B).
/// Part of the scene so that config/experiment.yaml holds no value that depends on the scene; the simulator itself
/// ignores it. Places are postures given as fractions of each joint's range, so that they suit every arm.
struct TestBoxConfig {
  Eigen::Vector3d size{0.08, 0.08, 0.15};  ///< edge lengths [m]: along link 2, across it, height
  double yaw = 0.0;                        ///< about z, from link 2's direction at the touch posture [rad], |yaw| <= pi/2
  Eigen::Vector2d place_a{0.20, 0.25};     ///< the posture at which link 2 touches the box at A, fractions in [0, 1]
  Eigen::Vector2d place_b{0.85, 0.45};     ///< never seen while learning
  double along = 0.7;                      ///< the box's centre along link 2, fraction of its length, (0, 1]
  double gap = 0.005;                      ///< between link 2 and the box's nearest point at the touch posture [m]
};

/// Everything that defines a simulated scene. Defaults follow the paper's setting.
struct SceneConfig {
  ArmConfig arm;
  CameraConfig camera;
  BackgroundConfig background;
  std::vector<Box> obstacles;  ///< the scene's own: they stay while the driver places and removes its test box
  TestBoxConfig test_box;
  ArmTexture arm_texture = ArmTexture::kConfetti;
  ObstacleTexture obstacle_texture = ObstacleTexture::kOwn;
  double max_substep = 0.00872664626;  ///< largest joint sub-step checked for collision [rad] (0.5 deg)
  bool stop_at_contact = false;  ///< false: a blocked command leaves the arm where it was (paper Eq. 6)
  double pixel_noise_stddev = 0.0;  ///< Gaussian pixel noise [intensity levels of 255], 0 = off
  std::uint32_t noise_seed = 1;     ///< seeds the pixel noise
  std::uint32_t texture_seed = 7;   ///< seeds every surface texture
  double texels_per_metre = 1500.0; ///< texture resolution on every surface
};

/// Throws ConfigError naming the first offending parameter (dotted path, e.g. "arm.link_length[1]").
void validate(const SceneConfig& config);

/// Throws ConfigError if a box has a non-finite pose or a non-positive/NaN size, or (given the table height
/// `floor_z`) reaches below the table; `parameter` prefixes the name.
void validateBox(const Box& box, const std::string& parameter, double floor_z = -1e300);

}  // namespace sim
}  // namespace visual_collision_learning

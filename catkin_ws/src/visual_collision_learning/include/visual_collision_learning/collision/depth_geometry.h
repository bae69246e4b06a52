#pragma once

// The 3-D pieces of the geometric contact recogniser (ROS-free): a depth image with its pinhole intrinsics, the
// table plane fitted to it, and a rigid transform between two point sets fitted by RANSAC.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace visual_collision_learning {
namespace collision {

/// A depth image (metres along the optical axis, row-major, NaN or <= 0 where nothing was measured) and the
/// intrinsics of the camera it is registered to (the left camera's: sensor_msgs/CameraInfo K).
struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<float> depth_m;  ///< width * height values [m]
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;  ///< [px]

  /// Why this image cannot be used, or "" when it can: sizes agree, fx and fy finite and > 0, cx and cy finite.
  std::string validationError() const;
  /// The point seen at pixel (u, v) [px] in the camera's optical frame [m]: the median of the valid depths within
  /// radius_px (a square window); nullopt when none is valid or (u, v) is outside the image.
  std::optional<Eigen::Vector3d> pointAt(double u, double v, int radius_px = 0) const;
  /// The point at depth z along pixel (u, v)'s ray.
  Eigen::Vector3d backProject(double u, double v, double z) const;
};

/// A plane n . X + offset = 0 with |n| = 1, n pointing towards the camera (the origin lies on its positive side).
struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;
  /// Signed distance [m] above the plane (towards the camera).
  double height(const Eigen::Vector3d& x) const { return normal.dot(x) + offset; }
};

/// The table: the plane holding most of the image. RANSAC over the valid depths of every stride_px-th pixel
/// (planes through 3 samples, inliers within tolerance_m; seeded, so the same image gives the same plane), then
/// least squares on the inliers. nullopt when fewer than 3 valid samples exist or no plane holds half of them.
/// `inlier_fraction`, when given, receives the fraction of samples within tolerance_m of the result.
std::optional<Plane> fitTablePlane(const DepthImage& depth, int stride_px, double tolerance_m, std::uint32_t seed,
                                   double* inlier_fraction = nullptr);

/// A rigid transform dst ~ rotation * src + translation and the pairs it explains.
struct RigidFit {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  std::vector<int> inliers;  ///< indices of the pairs within the inlier distance, ascending
};

/// RANSAC over minimal samples of 3 pairs (least-squares rigid fit, Umeyama without scale), `iterations` of them
/// from a generator seeded with `seed`; the best sample's inliers (|R src + t - dst| <= inlier_m) are refitted
/// once and counted again. Samples collinear in src or dst are skipped. An `accept` predicate, when given, vetoes a
/// candidate transform (e.g. a tilt no object standing on the table can take). nullopt when fewer than
/// max(3, min_inliers) pairs agree, or when the agreeing source points lie along a line (their second principal
/// spread below inlier_m: the rotation about that line is undetermined).
/// @throws std::invalid_argument when src and dst differ in size or a point is not finite.
std::optional<RigidFit> fitRigidRansac(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                                       int iterations, double inlier_m, int min_inliers, std::uint32_t seed,
                                       const std::function<bool(const Eigen::Matrix3d&)>& accept = {});

}  // namespace collision
}  // namespace visual_collision_learning

#pragma once

#include "visual_collision_learning/sim/pinhole_camera.h"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <optional>

namespace visual_collision_learning {
namespace evaluation {

/// The arm's surface seen at one pixel, in world.
struct SurfacePoint {
  int link = 0;                                 ///< 1 or 2, from the label image
  Eigen::Vector3d world = Eigen::Vector3d::Zero();  ///< [m]
};

/// The surface point under pixel `px` [px]: its link from `labels` (CV_8UC1, 1 link 1, 2 link 2) and its depth
/// from `depth` (CV_32FC1 [m], the same camera) at the rounded pixel, back-projected from `px` itself through
/// `camera` (intrinsics and world_from_optical): \f[ X = T_{world,optical} \, z \left(\frac{u - c_x}{f_x},
/// \frac{v - c_y}{f_y}, 1\right) \f]. nullopt when `px` is not finite, its rounded pixel is outside either image,
/// off the arm (background, obstacle), or without a finite positive depth.
std::optional<SurfacePoint> surfacePointUnder(const sim::PinholeCamera& camera, const cv::Mat& labels,
                                              const cv::Mat& depth, const Eigen::Vector2d& px);

/// A material point of the arm: which link it belongs to and where it sits in that link's frame.
struct MaterialPoint {
  int link = 0;                                        ///< 1 or 2
  Eigen::Vector3d in_link = Eigen::Vector3d::Zero();   ///< in the link's frame (ArmPoses::link1 or link2) [m]
};

/// surfacePointUnder() carried into its link's frame, with the link poses in world of the same frame.
std::optional<MaterialPoint> materialPointUnder(const sim::PinholeCamera& camera, const cv::Mat& labels,
                                                const cv::Mat& depth, const Eigen::Vector2d& px,
                                                const Eigen::Isometry3d& world_from_link1,
                                                const Eigen::Isometry3d& world_from_link2);

}  // namespace evaluation
}  // namespace visual_collision_learning

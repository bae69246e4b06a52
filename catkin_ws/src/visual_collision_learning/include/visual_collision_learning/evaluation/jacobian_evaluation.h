#pragma once

#include "visual_collision_learning/sim/arm_kinematics.h"
#include "visual_collision_learning/sim/pinhole_camera.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <optional>

namespace visual_collision_learning {
namespace evaluation {

/// The exact image Jacobian [px/rad] of a point fixed to link `link` (1 or 2), given in that link's frame,
/// at posture q: \f[ J = \frac{\partial \pi}{\partial X} \left[ z \times (X - o_1),\; z \times (X - o_2) \right] \f]
/// with the second column zero for a point on link 1 (joint 2 does not move it).
Eigen::Matrix2d trueImageJacobian(const sim::ArmKinematics& kinematics, const sim::PinholeCamera& camera, int link,
                                  const Eigen::Vector3d& point_in_link, const Eigen::Vector2d& q);

/// The ground truth of one command for the cell errors: the exact Jacobian of the surface point under the
/// observed body, which is what the estimator would find from perfect observations of that point.
struct TrueJacobianSample {
  Eigen::Vector2d q;   ///< posture before the command [rad]
  Eigen::Vector2d dq;  ///< the joint motion, q_after - q_before [rad]
  Eigen::Matrix2d J;   ///< exact image Jacobian of that surface point at q [px/rad]
};

/// The material point under the body position `body_px` [px] in the after image — materialPointUnder() through
/// `camera`, with `labels` (CV_8UC1, 1 link 1, 2 link 2) and `depth` (CV_32FC1 [m], the same camera) and the link
/// poses of the kinematics at `q_after` — and its exact Jacobian at `q_before` [rad]. nullopt when a posture is
/// not finite or there is no material point under `body_px` (outside either image, off the arm, no depth).
std::optional<TrueJacobianSample> trueJacobianSample(const sim::ArmKinematics& kinematics,
                                                     const sim::PinholeCamera& camera, const cv::Mat& labels,
                                                     const cv::Mat& depth, const Eigen::Vector2d& body_px,
                                                     const Eigen::Vector2d& q_before, const Eigen::Vector2d& q_after);

/// \f[ \| J_{est} - J_{true} \|_F / \| J_{true} \|_F \f]
double relativeError(const Eigen::Matrix2d& estimate, const Eigen::Matrix2d& truth);

}  // namespace evaluation
}  // namespace visual_collision_learning

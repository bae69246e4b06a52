#include "visual_collision_learning/evaluation/jacobian_evaluation.h"

#include "visual_collision_learning/evaluation/surface_point.h"

#include <stdexcept>

namespace visual_collision_learning {
namespace evaluation {

Eigen::Matrix2d trueImageJacobian(const sim::ArmKinematics& kinematics, const sim::PinholeCamera& camera, int link,
                                  const Eigen::Vector3d& point_in_link, const Eigen::Vector2d& q) {
  if (link != 1 && link != 2) throw std::invalid_argument("trueImageJacobian: link must be 1 or 2");
  const sim::ArmPoses poses = kinematics.poses(q);
  const Eigen::Vector3d x = (link == 1 ? poses.link1 : poses.link2) * point_in_link;
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  Eigen::Matrix<double, 3, 2> dx_dq;
  dx_dq.col(0) = z.cross(x - poses.link1.translation());
  dx_dq.col(1) = link == 2 ? Eigen::Vector3d(z.cross(x - poses.link2.translation())) : Eigen::Vector3d::Zero();
  const Eigen::Matrix3d r_t = camera.world_from_optical.linear().transpose();
  const Eigen::Vector3d c = camera.world_from_optical.inverse() * x;
  Eigen::Matrix<double, 2, 3> dpi_dc;
  dpi_dc << camera.fx / c.z(), 0.0, -camera.fx * c.x() / (c.z() * c.z()), 0.0, camera.fy / c.z(),
      -camera.fy * c.y() / (c.z() * c.z());
  return dpi_dc * r_t * dx_dq;
}

std::optional<TrueJacobianSample> trueJacobianSample(const sim::ArmKinematics& kinematics,
                                                     const sim::PinholeCamera& camera, const cv::Mat& labels,
                                                     const cv::Mat& depth, const Eigen::Vector2d& body_px,
                                                     const Eigen::Vector2d& q_before, const Eigen::Vector2d& q_after) {
  if (!q_before.allFinite() || !q_after.allFinite()) return std::nullopt;
  const sim::ArmPoses after = kinematics.poses(q_after);
  const auto point = materialPointUnder(camera, labels, depth, body_px, after.link1, after.link2);
  if (!point) return std::nullopt;  // no surface point to follow
  return TrueJacobianSample{q_before, q_after - q_before,
                            trueImageJacobian(kinematics, camera, point->link, point->in_link, q_before)};
}

double relativeError(const Eigen::Matrix2d& estimate, const Eigen::Matrix2d& truth) {
  return (estimate - truth).norm() / truth.norm();
}

}  // namespace evaluation
}  // namespace visual_collision_learning

#include "visual_collision_learning/evaluation/surface_point.h"

#include <cmath>
#include <cstdint>

namespace visual_collision_learning {
namespace evaluation {

std::optional<SurfacePoint> surfacePointUnder(const sim::PinholeCamera& camera, const cv::Mat& labels,
                                              const cv::Mat& depth, const Eigen::Vector2d& px) {
  if (!px.allFinite()) return std::nullopt;
  const int u = static_cast<int>(std::lround(px.x())), r = static_cast<int>(std::lround(px.y()));
  if (u < 0 || r < 0 || u >= labels.cols || r >= labels.rows || u >= depth.cols || r >= depth.rows) return std::nullopt;
  const int link = labels.at<std::uint8_t>(r, u);
  if (link != 1 && link != 2) return std::nullopt;  // off the arm: no material point to follow
  const float z = depth.at<float>(r, u);
  if (!std::isfinite(z) || z <= 0) return std::nullopt;
  // The rounded pixel says what is there; the sub-pixel position says where along its ray.
  return SurfacePoint{link, camera.backProject(px.x(), px.y(), z)};
}

std::optional<MaterialPoint> materialPointUnder(const sim::PinholeCamera& camera, const cv::Mat& labels,
                                                const cv::Mat& depth, const Eigen::Vector2d& px,
                                                const Eigen::Isometry3d& world_from_link1,
                                                const Eigen::Isometry3d& world_from_link2) {
  const std::optional<SurfacePoint> s = surfacePointUnder(camera, labels, depth, px);
  if (!s) return std::nullopt;
  const Eigen::Isometry3d& link = s->link == 1 ? world_from_link1 : world_from_link2;
  return MaterialPoint{s->link, link.inverse() * s->world};
}

}  // namespace evaluation
}  // namespace visual_collision_learning

#pragma once

#include "visual_collision_learning/planning/grid_planner.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <vector>

namespace visual_collision_learning {
namespace planning {

/// What one goal's debug image shows.
struct ReachDrawing {
  std::vector<Eigen::Vector2d> path;               ///< body positions so far [px], the start first
  Eigen::Vector2d target = Eigen::Vector2d::Zero();  ///< [px]
  std::vector<Eigen::Vector2d> collision_features;  ///< recognised in the latest image [px]
};

/// The paper's Figures 9 and 10 on a copy of `rgb` (CV_8UC3, RGB order): the planner's grid faint, its blocked
/// transitions as red bars on the cell edge they cross, the body positions green joined by a line, the target
/// black, collision-relevant features red. @throws std::invalid_argument for an empty or non-CV_8UC3 image.
cv::Mat drawReach(const cv::Mat& rgb, const GridPlanner& planner, const ReachDrawing& drawing);

}  // namespace planning
}  // namespace visual_collision_learning

#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <limits>

namespace visual_collision_learning {
namespace evaluation {

/// One motor command as the evaluator sees it, from data a real arm and the body detector also give (a rosbag
/// holds it): the arm's report (arm/step) joined by command id with the primary matcher's body observation.
struct CommandObservation {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::uint32_t id = 0;                                            ///< the command's id
  bool body_found = false;                                         ///< the body detector found the body
  Eigen::Vector2d body_px{kNaN, kNaN};                             ///< body position after the command [px]
  Eigen::Vector2d body_displacement_px{kNaN, kNaN};                ///< the body's mean displacement [px]
  Eigen::Vector2d q_before{kNaN, kNaN};                            ///< [rad]; NaN when the step lacks it
  Eigen::Vector2d q_after{kNaN, kNaN};                             ///< [rad]; NaN when the step lacks it
};

}  // namespace evaluation
}  // namespace visual_collision_learning

#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace visual_collision_learning {
namespace evaluation {

/// Plain versions of the messages the evaluator reads, as a live run or a recorded one (rosbag) gives them.
/// Stamps are the messages' header stamps in ns: they join the parts of one frame.

/// An image and whatever owns its pixels (a message): a cv::Mat header over a message's data does not own it.
struct SharedImage {
  cv::Mat image;
  std::shared_ptr<const void> owner;  ///< keeps `image`'s data alive; empty when `image` owns it
};

/// One frame's ground truth (ground_truth/state): poses in world.
struct FrameTruth {
  std::uint32_t id = 0;                                                    ///< the command's id
  Eigen::Isometry3d link1 = Eigen::Isometry3d::Identity();                 ///< origin at joint 1
  Eigen::Isometry3d link2 = Eigen::Isometry3d::Identity();                 ///< origin at joint 2
  Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();                  ///< link 2's tip
  Eigen::Isometry3d left_camera = Eigen::Isometry3d::Identity();           ///< left optical frame
  std::vector<double> obstacle_distances;  ///< least arm-obstacle distance per obstacle [m]; empty without obstacles
  bool hit_obstacle = false;  ///< GroundTruthState.blocked: the commanded motion hit an obstacle
};

/// One body observation (body, body_detector/compare, body/tracked).
struct BodyInput {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::int64_t stamp_ns = 0;  ///< the after image's
  std::string frame_id;       ///< the after image's camera frame (carried into reports)
  std::uint32_t id = 0;       ///< the command's
  std::string matcher;
  bool found = false;
  Eigen::Vector2d position_px{kNaN, kNaN};      ///< cluster centroid (body/tracked: reference point), after image [px]
  Eigen::Vector2d displacement_px{kNaN, kNaN};  ///< the body's mean displacement [px]
  double processing_ms = 0;                     ///< the detector's matching, mean shift and selection [ms]
};

/// The matches one matcher accepted between the frames before and after a command (body_detector/matches).
struct MatchesInput {
  std::int64_t stamp_ns = 0;         ///< the after image's
  std::int64_t before_stamp_ns = 0;  ///< the before image's
  std::uint32_t id = 0;
  std::string matcher;
  std::vector<std::pair<int, int>> pairs;  ///< (before keypoint index, after keypoint index)
};

/// The arm's report of one command (arm/step).
struct StepInput {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::uint32_t id = 0;
  Eigen::Vector2d q_before{kNaN, kNaN};  ///< [rad]; NaN when the report lacks it
  Eigen::Vector2d q_after{kNaN, kNaN};   ///< [rad]; NaN when the report lacks it
};

}  // namespace evaluation
}  // namespace visual_collision_learning

#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <utility>
#include <vector>

namespace visual_collision_learning {
namespace evaluation {

/// Ground-truth judgement of one body observation (paper §4.2: "around the link" and "on the link").
struct BodyVerdict {
  bool found = false;
  bool near_link = false;  ///< the body position lies within `near_px` of an arm pixel
  bool on_link = false;    ///< the body position's pixel is an arm pixel
  double distance_px = -1; ///< to the nearest arm pixel (0 on the link), -1 if none within the search window
};

/// `labels`: CV_8UC1 ground-truth labels (1 link 1, 2 link 2 are the arm).
BodyVerdict judgeBody(const cv::Mat& labels, bool found, const cv::Point2d& position, double near_px);

/// Left camera as the evaluator sees it: intrinsics and pose in world.
struct EvalCamera {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
  Eigen::Isometry3d world_from_optical = Eigen::Isometry3d::Identity();
};

/// Everything needed to judge the matches of one frame pair on "the hand": the distal half of link 2.
struct HandMatchInput {
  std::vector<cv::Point2f> before_points;     ///< keypoint positions, before frame [px]
  std::vector<cv::Point2f> after_points;      ///< keypoint positions, after frame [px]
  std::vector<std::pair<int, int>> matches;   ///< (before index, after index)
  cv::Mat before_labels;                      ///< CV_8UC1
  cv::Mat before_depth;                       ///< CV_32FC1 [m], left optical frame
  Eigen::Isometry3d link2_before = Eigen::Isometry3d::Identity();  ///< world
  Eigen::Isometry3d link2_after = Eigen::Isometry3d::Identity();   ///< world
  double link2_length = 0;                    ///< joint 2 to tip [m]
  EvalCamera camera;
  double tolerance_px = 3.0;                  ///< a match within this of the true position is correct
};

/// Table 2 of the paper for one frame pair.
struct HandMatchCounts {
  int features = 0;  ///< before keypoints on the hand whose true after position is in the image
  int success = 0;   ///< matched within tolerance of where the surface point really went
  int no_match = 0;  ///< Failure 1: no match at all
  int wrong = 0;     ///< Failure 2: matched elsewhere
  int repeatable = 0;  ///< some after keypoint lies within tolerance of the true position (SIFT re-detected it)

  HandMatchCounts& operator+=(const HandMatchCounts& o) {
    features += o.features;
    success += o.success;
    no_match += o.no_match;
    wrong += o.wrong;
    repeatable += o.repeatable;
    return *this;
  }
};

/// Where the surface point under each hand keypoint went (surfacePointUnder(), carried by link 2's poses and
/// projected through the camera), and how the matcher did on it within `input.tolerance_px`. Keypoints without
/// depth or off the hand are not counted.
HandMatchCounts evaluateHandMatching(const HandMatchInput& input);

/// The same, once per tolerance of `tolerances_px` [px] (in order; `input.tolerance_px` is not used): the same
/// hand features and no_match at each, success, wrong and repeatable by each tolerance. One pass over the
/// keypoints, so that a table at several tolerances costs about what one does.
std::vector<HandMatchCounts> evaluateHandMatching(const HandMatchInput& input,
                                                  const std::vector<double>& tolerances_px);

}  // namespace evaluation
}  // namespace visual_collision_learning

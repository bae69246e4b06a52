#pragma once

#include "visual_collision_learning/vision/feature_matcher.h"

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace visual_collision_learning {
namespace vision {

/// What BodyDetector::detect found for one before/after frame pair (the `body` topic's content).
struct BodyResult {
  bool found = false;
  std::string reason;                         ///< why not found (empty when found)
  cv::Point2d position;                       ///< body position: mean of p_i(t + dt) over the members [pixels]
  std::vector<int> member_indices;            ///< members, indices into the AFTER frame's keypoints, ascending (kPlain may repeat one)
  std::vector<int> member_before_indices;     ///< the same members' before-keypoints, in the same order
  cv::Point2d mean_displacement_px;           ///< mean v_i over the members [pixels]
  double mean_displacement_norm_px = 0.0;     ///< mean |v_i| over the members, the Eq. 2 score [pixels]
  int cluster_count = 0;                      ///< mean shift clusters found (all sizes)
  int matched_count = 0;                      ///< accepted matches
  int unmatched_count = 0;                    ///< after-keypoints without a match (= unmatched_after_indices.size())
  std::vector<int> unmatched_after_indices;   ///< ascending; the paper's red circles in the after frame
  std::vector<int> unmatched_before_indices;  ///< ascending; red circles in the before frame
  std::vector<Match> matches;                 ///< all accepted matches (sorted by before index)
};

}  // namespace vision
}  // namespace visual_collision_learning

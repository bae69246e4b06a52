#pragma once

#include "visual_collision_learning/vision/feature_matcher.h"
#include "visual_collision_learning/vision/feature_set.h"

#include <opencv2/core.hpp>

#include <vector>

namespace visual_collision_learning {
namespace vision {

/// A matched feature as a point in R^4 for clustering, [v_i^T, p_i^T]^T (paper §3.1):
/// \f[ {\bf v}_i = {\bf p}_i(t+\Delta t) - {\bf p}_i(t) \f] (Eq. 1) and p_i = p_i(t + dt).
struct MotionPoint {
  cv::Point2d displacement;  ///< v_i [pixels]
  cv::Point2d position;      ///< p_i(t + dt), in the after frame [pixels]
};

/// One MotionPoint per match, in the order of `matches`. Indices must be valid for both sets.
std::vector<MotionPoint> motionPoints(const FeatureSet& before, const FeatureSet& after,
                                      const std::vector<Match>& matches);

}  // namespace vision
}  // namespace visual_collision_learning

#pragma once

#include "visual_collision_learning/vision/body_result.h"
#include "visual_collision_learning/vision/feature_set.h"

#include <opencv2/core.hpp>

#include <vector>

namespace visual_collision_learning {
namespace vision {

/// Colours (R, G, B order) and sizes of the debug image.
struct DebugDrawStyle {
  cv::Scalar matched_color{0, 0, 255};    ///< blue circles: matched keypoints (paper Fig. 2)
  cv::Scalar unmatched_color{255, 0, 0};  ///< red circles: unmatched keypoints
  cv::Scalar cluster_color{255, 255, 0};  ///< yellow: convex hull and 2-sigma ellipse of the body cluster
  cv::Scalar centroid_color{0, 255, 0};   ///< green: the body position (paper Figs. 9, 10)
  int thickness = 1;                      ///< [pixels]
  double min_radius_px = 2.0;             ///< smallest circle drawn [pixels]; circles have radius size / 2
  bool draw_hull = true;
  bool draw_ellipse = true;
};

/// One flag per after-keypoint: false for body.unmatched_after_indices, true otherwise.
std::vector<bool> matchedAfterFlags(std::size_t after_count, const BodyResult& body);

/// The after frame annotated like the paper's Figures 1, 2 and 7: keypoint circles sized by scale (blue
/// matched, red unmatched), the body cluster outlined and its centroid marked when body.found.
/// @param after_image the after frame, CV_8UC1, CV_8UC3 (RGB) or CV_8UC4 (RGBA)
/// @param matched one flag per after keypoint
/// @return a new CV_8UC3 RGB image of the same size
/// @throws std::invalid_argument when the image is empty or of another type, or matched.size() != after.size()
cv::Mat drawBodyDebugImage(const cv::Mat& after_image, const FeatureSet& after, const std::vector<bool>& matched,
                           const BodyResult& body, const DebugDrawStyle& style = DebugDrawStyle());

}  // namespace vision
}  // namespace visual_collision_learning

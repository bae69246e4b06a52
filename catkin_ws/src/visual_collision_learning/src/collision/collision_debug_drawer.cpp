#include "visual_collision_learning/collision/collision_debug_drawer.h"

#include <opencv2/imgproc.hpp>

#include <stdexcept>

namespace visual_collision_learning {
namespace collision {

cv::Mat drawCollisionDebugImage(const cv::Mat& after_image, const vision::FeatureSet& after, const StepReport& report) {
  if (after_image.empty()) throw std::invalid_argument("drawCollisionDebugImage: empty image");
  cv::Mat out;
  if (after_image.type() == CV_8UC3) {
    out = after_image.clone();
  } else if (after_image.type() == CV_8UC1) {
    cv::cvtColor(after_image, out, cv::COLOR_GRAY2RGB);
  } else {
    throw std::invalid_argument("drawCollisionDebugImage: the image must be CV_8UC3 or CV_8UC1");
  }
  auto circle = [&](int i, const cv::Scalar& colour, int thickness) {
    if (i < 0 || static_cast<std::size_t>(i) >= after.size()) {
      throw std::invalid_argument("drawCollisionDebugImage: keypoint index " + std::to_string(i) + " outside the frame");
    }
    const vision::Keypoint& k = after.keypoints[static_cast<std::size_t>(i)];
    cv::circle(out, cv::Point2f(k.x, k.y), std::max(2, static_cast<int>(k.size / 2)), colour, thickness, cv::LINE_AA);
  };
  for (int i : report.emerged) circle(i, cv::Scalar(255, 0, 0), 1);
  for (const DroppedFeature& d : report.filtered.dropped) circle(d.index, cv::Scalar(150, 150, 150), 1);
  for (int i : report.memorised) circle(i, cv::Scalar(255, 255, 0), 2);
  if (!report.recognitions.empty()) {
    for (int i : report.recognitions.front().feature_indices) circle(i, cv::Scalar(255, 0, 255), 2);
  }
  if (report.body_tracked.known) {
    cv::drawMarker(out, cv::Point2d(report.body_tracked.position_px.x(), report.body_tracked.position_px.y()),
                   cv::Scalar(0, 255, 0), cv::MARKER_CROSS, 14, 2);
  }
  return out;
}

}  // namespace collision
}  // namespace visual_collision_learning

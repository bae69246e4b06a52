#include "visual_collision_learning/vision/debug_drawer.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace visual_collision_learning {
namespace vision {

std::vector<bool> matchedAfterFlags(std::size_t after_count, const BodyResult& body) {
  std::vector<bool> matched(after_count, true);
  for (int j : body.unmatched_after_indices) {
    if (j >= 0 && static_cast<std::size_t>(j) < after_count) matched[j] = false;
  }
  return matched;
}

cv::Mat drawBodyDebugImage(const cv::Mat& after_image, const FeatureSet& after, const std::vector<bool>& matched,
                           const BodyResult& body, const DebugDrawStyle& style) {
  if (after_image.empty()) throw std::invalid_argument("drawBodyDebugImage: the after image is empty");
  if (matched.size() != after.size()) {
    std::ostringstream s;
    s << "drawBodyDebugImage: " << matched.size() << " matched flags for " << after.size() << " keypoints";
    throw std::invalid_argument(s.str());
  }
  cv::Mat canvas;
  switch (after_image.type()) {
    case CV_8UC1:
      cv::cvtColor(after_image, canvas, cv::COLOR_GRAY2RGB);
      break;
    case CV_8UC3:
      canvas = after_image.clone();
      break;
    case CV_8UC4:
      cv::cvtColor(after_image, canvas, cv::COLOR_RGBA2RGB);
      break;
    default: {
      std::ostringstream s;
      s << "drawBodyDebugImage: unsupported image type " << after_image.type()
        << "; expected CV_8UC1, CV_8UC3 or CV_8UC4";
      throw std::invalid_argument(s.str());
    }
  }

  const int t = std::max(1, style.thickness);
  for (std::size_t i = 0; i < after.size(); ++i) {
    const Keypoint& k = after.keypoints[i];
    const double radius = std::max(style.min_radius_px, 0.5 * static_cast<double>(k.size));
    cv::circle(canvas, cv::Point(cvRound(k.x), cvRound(k.y)), cvRound(radius),
               matched[i] ? style.matched_color : style.unmatched_color, t, cv::LINE_AA);
  }

  if (!body.found) return canvas;
  std::vector<cv::Point2f> members;
  for (int j : body.member_indices) {
    if (j >= 0 && static_cast<std::size_t>(j) < after.size())
      members.emplace_back(after.keypoints[j].x, after.keypoints[j].y);
  }
  if (style.draw_hull && members.size() >= 3) {
    std::vector<cv::Point2f> hull;
    cv::convexHull(members, hull);
    std::vector<cv::Point> polygon;
    for (const cv::Point2f& p : hull) polygon.emplace_back(cvRound(p.x), cvRound(p.y));
    cv::polylines(canvas, polygon, true, style.cluster_color, t, cv::LINE_AA);
  }
  if (style.draw_ellipse && members.size() >= 2) {
    // 2-sigma ellipse of the member positions: the paper's red ellipse (Fig. 1).
    cv::Mat data(static_cast<int>(members.size()), 2, CV_64F);
    for (int r = 0; r < data.rows; ++r) {
      data.at<double>(r, 0) = members[r].x;
      data.at<double>(r, 1) = members[r].y;
    }
    cv::Mat covariance, mean;
    cv::calcCovarMatrix(data, covariance, mean, cv::COVAR_NORMAL | cv::COVAR_ROWS | cv::COVAR_SCALE, CV_64F);
    cv::Mat eigenvalues, eigenvectors;
    cv::eigen(covariance, eigenvalues, eigenvectors);
    const double a = 2.0 * std::sqrt(std::max(0.0, eigenvalues.at<double>(0)));
    const double b = 2.0 * std::sqrt(std::max(0.0, eigenvalues.at<double>(1)));
    const double angle_deg = std::atan2(eigenvectors.at<double>(0, 1), eigenvectors.at<double>(0, 0)) * 180.0 / CV_PI;
    cv::ellipse(canvas, cv::Point(cvRound(body.position.x), cvRound(body.position.y)),
                cv::Size(std::max(1, cvRound(a)), std::max(1, cvRound(b))), angle_deg, 0, 360, style.cluster_color, t,
                cv::LINE_AA);
  }
  const cv::Point c(cvRound(body.position.x), cvRound(body.position.y));
  cv::circle(canvas, c, 6, style.centroid_color, -1, cv::LINE_AA);
  cv::drawMarker(canvas, c, cv::Scalar(0, 0, 0), cv::MARKER_CROSS, 12, 1, cv::LINE_8);
  return canvas;
}

}  // namespace vision
}  // namespace visual_collision_learning

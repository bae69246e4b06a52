#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace visual_collision_learning {
namespace vision {

/// Width of a SIFT descriptor (floats per row of FeatureSet::descriptors).
constexpr int kDescriptorSize = 128;

/// One SIFT keypoint in image coordinates (origin at the top-left pixel's top-left corner, x right,
/// y down, as OpenCV's cv::KeyPoint).
struct Keypoint {
  float x = 0.0f;         ///< column [pixels]
  float y = 0.0f;         ///< row [pixels]
  float size = 0.0f;      ///< diameter of the keypoint's neighbourhood [pixels]
  float angle = -1.0f;    ///< orientation [degrees, 0..360), -1 when not applicable
  float response = 0.0f;  ///< detector response (contrast), unitless
  int octave = 0;         ///< OpenCV's packed octave/layer word, as cv::KeyPoint::octave
};

/// The SIFT features of one frame: keypoints and one descriptor row per keypoint.
/// Computed once per frame (SiftExtractor); matching, the body detector and the noise store consume it.
struct FeatureSet {
  std::vector<Keypoint> keypoints;
  cv::Mat descriptors;  ///< N x kDescriptorSize, CV_32F; row i belongs to keypoints[i]

  std::size_t size() const { return keypoints.size(); }
  bool empty() const { return keypoints.empty(); }

  /// Why this set is malformed, or an empty string when it is well formed: descriptors must be
  /// CV_32F, kDescriptorSize wide, one row per keypoint (an empty Mat is accepted for zero keypoints),
  /// and keypoint coordinates finite.
  std::string validationError() const;
};

/// Converts OpenCV keypoints (field by field, no rounding).
std::vector<Keypoint> fromCvKeypoints(const std::vector<cv::KeyPoint>& keypoints);
/// Converts to OpenCV keypoints, e.g. for cv::drawKeypoints (class_id is -1).
std::vector<cv::KeyPoint> toCvKeypoints(const std::vector<Keypoint>& keypoints);

}  // namespace vision
}  // namespace visual_collision_learning

#include "visual_collision_learning/vision/feature_set.h"

#include <cmath>
#include <sstream>

namespace visual_collision_learning {
namespace vision {

std::string FeatureSet::validationError() const {
  std::ostringstream why;
  const int n = static_cast<int>(keypoints.size());
  if (descriptors.empty()) {
    if (n != 0) {
      why << "descriptors are empty but there are " << n << " keypoints";
      return why.str();
    }
  } else {
    if (descriptors.type() != CV_32F) {
      why << "descriptors must be CV_32F (type " << CV_32F << "), got type " << descriptors.type();
      return why.str();
    }
    if (descriptors.cols != kDescriptorSize) {
      why << "descriptors must be " << kDescriptorSize << " wide, got " << descriptors.cols;
      return why.str();
    }
    if (descriptors.rows != n) {
      why << "descriptor rows (" << descriptors.rows << ") do not match the keypoint count (" << n << ")";
      return why.str();
    }
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(keypoints[i].x) || !std::isfinite(keypoints[i].y)) {
      why << "keypoint " << i << " has a non-finite position";
      return why.str();
    }
  }
  return std::string();
}

std::vector<Keypoint> fromCvKeypoints(const std::vector<cv::KeyPoint>& keypoints) {
  std::vector<Keypoint> out;
  out.reserve(keypoints.size());
  for (const cv::KeyPoint& k : keypoints) {
    out.push_back(Keypoint{k.pt.x, k.pt.y, k.size, k.angle, k.response, k.octave});
  }
  return out;
}

std::vector<cv::KeyPoint> toCvKeypoints(const std::vector<Keypoint>& keypoints) {
  std::vector<cv::KeyPoint> out;
  out.reserve(keypoints.size());
  for (const Keypoint& k : keypoints) {
    out.emplace_back(cv::Point2f(k.x, k.y), k.size, k.angle, k.response, k.octave, -1);
  }
  return out;
}

}  // namespace vision
}  // namespace visual_collision_learning

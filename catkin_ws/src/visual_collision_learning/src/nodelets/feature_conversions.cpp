#include "feature_conversions.h"

#include <string>

namespace visual_collision_learning {

void toMessage(const vision::FeatureSet& features, FeatureFrame& msg) {
  msg.keypoints.resize(features.size());
  for (std::size_t i = 0; i < features.size(); ++i) {
    const vision::Keypoint& k = features.keypoints[i];
    Keypoint& m = msg.keypoints[i];
    m.x = k.x;
    m.y = k.y;
    m.size = k.size;
    m.angle = k.angle;
    m.response = k.response;
    m.octave = k.octave;
  }
  msg.descriptor_size = features.descriptors.empty() ? vision::kDescriptorSize : features.descriptors.cols;
  msg.descriptors.resize(features.descriptors.total());
  if (!features.descriptors.empty()) {
    const cv::Mat d = features.descriptors.isContinuous() ? features.descriptors : features.descriptors.clone();
    std::copy_n(d.ptr<float>(0), d.total(), msg.descriptors.begin());
  }
}

vision::FeatureSet fromMessage(const FeatureFrame& msg) {
  vision::FeatureSet features;
  const std::size_t n = msg.keypoints.size();
  if (msg.descriptor_size == 0 && n > 0) throw std::invalid_argument("FeatureFrame: descriptor_size is 0");
  if (msg.descriptors.size() != n * msg.descriptor_size) {
    throw std::invalid_argument("FeatureFrame: " + std::to_string(msg.descriptors.size()) + " descriptor values for " +
                                std::to_string(n) + " keypoints of width " + std::to_string(msg.descriptor_size));
  }
  features.keypoints.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Keypoint& m = msg.keypoints[i];
    features.keypoints[i] = vision::Keypoint{m.x, m.y, m.size, m.angle, m.response, m.octave};
  }
  if (n > 0) {
    features.descriptors = cv::Mat(static_cast<int>(n), static_cast<int>(msg.descriptor_size), CV_32F);
    std::copy(msg.descriptors.begin(), msg.descriptors.end(), features.descriptors.ptr<float>(0));
  } else {
    features.descriptors = cv::Mat(0, vision::kDescriptorSize, CV_32F);
  }
  return features;
}

void toMessage(const vision::BodyResult& body, BodyObservation& msg) {
  msg.found = body.found;
  msg.reason = body.reason;
  msg.position.x = body.position.x;
  msg.position.y = body.position.y;
  msg.position.z = 0.0;
  msg.members.assign(body.member_indices.begin(), body.member_indices.end());
  msg.mean_displacement = body.mean_displacement_norm_px;
  msg.displacement.x = body.mean_displacement_px.x;
  msg.displacement.y = body.mean_displacement_px.y;
  msg.displacement.z = 0.0;
  msg.matched = static_cast<std::uint32_t>(body.matched_count);
  msg.unmatched = static_cast<std::uint32_t>(body.unmatched_count);
  msg.unmatched_indices.assign(body.unmatched_after_indices.begin(), body.unmatched_after_indices.end());
}

}  // namespace visual_collision_learning

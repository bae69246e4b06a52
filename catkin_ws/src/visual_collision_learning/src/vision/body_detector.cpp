#include "visual_collision_learning/vision/body_detector.h"

#include "visual_collision_learning/vision/body_selection.h"
#include "visual_collision_learning/vision/config_error.h"
#include "visual_collision_learning/vision/motion_point.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <numeric>
#include <sstream>

namespace visual_collision_learning {
namespace vision {

void BodyDetectorConfig::validate() const {
  matching.validate();
  mean_shift.validate();
  if (min_cluster_size < 1 || min_cluster_size > 100000) {
    throw ConfigError("min_cluster_size", mustBe("in [1, 100000]", min_cluster_size));
  }
  if (!(min_motion_px >= 0.0 && min_motion_px <= 1000.0)) {
    throw ConfigError("min_motion_px", mustBe("in [0, 1000]", min_motion_px));
  }
  if (!(motion_gate_px >= 0.0 && motion_gate_px <= min_motion_px)) {
    throw ConfigError("motion_gate_px", mustBe("in [0, min_motion_px]", motion_gate_px));
  }
}

BodyDetector::BodyDetector(const BodyDetectorConfig& config)
    : config_((config.validate(), config)), matcher_(config.matching), mean_shift_(config.mean_shift) {}

BodyResult BodyDetector::detect(const FeatureSet& before, const FeatureSet& after) const {
  BodyResult result;
  const std::string bad_before = before.validationError();
  if (!bad_before.empty()) {
    result.reason = "before frame: " + bad_before;
    return result;
  }
  const std::string bad_after = after.validationError();
  if (!bad_after.empty()) {
    result.reason = "after frame: " + bad_after;
    return result;
  }
  try {
    MatchResult matching = matcher_.match(before, after);
    result.matched_count = static_cast<int>(matching.matches.size());
    result.unmatched_count = static_cast<int>(matching.unmatched_after.size());
    result.unmatched_after_indices = std::move(matching.unmatched_after);
    result.unmatched_before_indices = std::move(matching.unmatched_before);
    result.matches = std::move(matching.matches);
    if (before.empty() || after.empty()) {
      result.reason = std::string(before.empty() ? "before" : "after") + " frame has no keypoints";
      return result;
    }
    if (result.matches.empty()) {
      result.reason = "no keypoint matched between the frames";
      return result;
    }

    const std::vector<MotionPoint> all_points = motionPoints(before, after, result.matches);
    // Cluster the moving matches only (see motion_gate_px); match_of maps a clustered point to its match.
    std::vector<MotionPoint> points;
    std::vector<std::size_t> match_of;
    for (std::size_t k = 0; k < all_points.size(); ++k) {
      const cv::Point2d v = all_points[k].displacement;
      if (config_.motion_gate_px <= 0.0 || std::hypot(v.x, v.y) >= config_.motion_gate_px) {
        points.push_back(all_points[k]);
        match_of.push_back(k);
      }
    }
    if (points.empty()) {
      result.reason = "nothing moved: no match moved " + std::to_string(config_.motion_gate_px) + " px or more";
      return result;
    }
    const MeanShiftResult clusters = mean_shift_.cluster(points);
    result.cluster_count = static_cast<int>(clusters.modes.size());
    const BodySelection selection =
        selectBodyCluster(points, clusters, config_.min_cluster_size, config_.min_motion_px);
    result.mean_displacement_norm_px = selection.mean_displacement_norm_px;
    if (!selection.found) {
      result.reason = selection.reason;
      return result;
    }

    std::vector<std::size_t> members;  // indices into points
    for (std::size_t k = 0; k < points.size(); ++k) {
      if (clusters.labels[k] == selection.cluster) members.push_back(k);
    }
    std::sort(members.begin(), members.end(), [&](std::size_t a, std::size_t b) {
      return result.matches[match_of[a]].after < result.matches[match_of[b]].after;
    });
    cv::Point2d position_sum(0.0, 0.0), displacement_sum(0.0, 0.0);
    for (std::size_t k : members) {
      result.member_indices.push_back(result.matches[match_of[k]].after);
      result.member_before_indices.push_back(result.matches[match_of[k]].before);
      position_sum += points[k].position;
      displacement_sum += points[k].displacement;
    }
    const double count = static_cast<double>(members.size());
    result.position = position_sum / count;
    result.mean_displacement_px = displacement_sum / count;
    result.found = true;
  } catch (const std::exception& e) {
    // Inputs were validated above; this is a last guard so that one bad frame never takes a nodelet down.
    result.found = false;
    result.reason = std::string("internal error: ") + e.what();
  }
  return result;
}

}  // namespace vision
}  // namespace visual_collision_learning

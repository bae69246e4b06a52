#include "visual_collision_learning/collision/emerged_features.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "visual_collision_learning/collision/config_error.h"

namespace visual_collision_learning {
namespace collision {

namespace {

void checkFrame(const char* caller, const vision::FeatureSet& frame, const std::vector<int>& indices) {
  const std::string bad = frame.validationError();
  if (!bad.empty()) throw std::invalid_argument(std::string(caller) + ": " + bad);
  for (int i : indices) {
    if (i < 0 || static_cast<std::size_t>(i) >= frame.size()) {
      std::ostringstream s;
      s << caller << ": index " << i << " is outside the frame's " << frame.size() << " keypoints";
      throw std::invalid_argument(s.str());
    }
  }
}

}  // namespace

void EmergedFilterConfig::validate() const {
  if (!(body_distance >= 0.0 && body_distance <= 1e4)) {
    throw ConfigError("collision.filter.body_distance", mustBe("in [0, 1e4]", body_distance));
  }
  if (!(noise_distance > 0.0 && noise_distance <= 1e4)) {
    throw ConfigError("collision.filter.noise_distance", mustBe("in (0, 1e4]", noise_distance));
  }
  if (!(near_body_px > 0.0 && near_body_px <= 1e5)) {
    throw ConfigError("collision.filter.near_body_px", mustBe("in (0, 1e5]", near_body_px));
  }
  if (!(min_size_px >= 0.0 && min_size_px <= 1e4)) {
    throw ConfigError("collision.filter.min_size_px", mustBe("in [0, 1e4]", min_size_px));
  }
}

std::string toString(DropReason reason) {
  switch (reason) {
    case DropReason::kTooSmall:
      return "too_small";
    case DropReason::kFarFromBody:
      return "far_from_body";
    case DropReason::kBodyUnknown:
      return "body_unknown";
    case DropReason::kNoise:
      return "noise";
    case DropReason::kBodyFeature:
      return "body_feature";
    case DropReason::kSeenBefore:
      return "seen_before";
  }
  return "unknown";
}

std::vector<int> emergedFeatures(const vision::FeatureSet& after, const vision::MatchResult& match_result) {
  checkFrame("emergedFeatures", after, match_result.unmatched_after);
  return match_result.unmatched_after;
}

EmergedFilterResult filterEmerged(const vision::FeatureSet& after, const std::vector<int>& indices,
                                  const vision::NoiseFeatureStore& noise_store,
                                  const std::optional<Eigen::Vector2d>& body_px, const EmergedFilterConfig& config,
                                  const vision::NoiseFeatureStore* body_features, const SceneMemory* scene) {
  config.validate();
  checkFrame("filterEmerged", after, indices);
  if (body_px && !body_px->allFinite()) throw std::invalid_argument("filterEmerged: the body position is not finite");
  EmergedFilterResult result;
  for (int i : indices) {
    const vision::Keypoint& k = after.keypoints[static_cast<std::size_t>(i)];
    if (config.min_size_px > 0.0 && k.size < config.min_size_px) {
      result.dropped.push_back(DroppedFeature{i, DropReason::kTooSmall, k.size});
      continue;
    }
    if (config.spatial_gate) {
      if (!body_px) {
        result.dropped.push_back(DroppedFeature{i, DropReason::kBodyUnknown, std::numeric_limits<double>::quiet_NaN()});
        continue;
      }
      const double d = (Eigen::Vector2d(k.x, k.y) - *body_px).norm();
      if (d > config.near_body_px) {
        result.dropped.push_back(DroppedFeature{i, DropReason::kFarFromBody, d});
        continue;
      }
    }
    if (scene && scene->seen(after, i)) {
      result.dropped.push_back(DroppedFeature{i, DropReason::kSeenBefore, 0.0});
      continue;
    }
    if (!noise_store.empty()) {
      const double d = noise_store.nearestDistance(after.descriptors.row(i));
      if (d < config.noise_distance) {
        result.dropped.push_back(DroppedFeature{i, DropReason::kNoise, d});
        continue;
      }
    }
    if (body_features && config.body_distance > 0.0 && !body_features->empty()) {
      const double d = body_features->nearestDistance(after.descriptors.row(i));
      if (d < config.body_distance) {
        result.dropped.push_back(DroppedFeature{i, DropReason::kBodyFeature, d});
        continue;
      }
    }
    result.kept.push_back(i);
  }
  return result;
}

}  // namespace collision
}  // namespace visual_collision_learning

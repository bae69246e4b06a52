#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "visual_collision_learning/collision/config_error.h"
#include "visual_collision_learning/collision/scene_memory.h"
#include "visual_collision_learning/vision/feature_matcher.h"
#include "visual_collision_learning/vision/feature_set.h"
#include "visual_collision_learning/vision/noise_feature_store.h"

namespace visual_collision_learning {
namespace collision {

/// Parameters of filterEmerged().
struct EmergedFilterConfig {
  /// An emerged feature whose descriptor lies at distance < noise_distance from a stored noise feature (the
  /// unmatched features of body acquisition, paper §3.3) is noise, in (0, 1e4] descriptor units (OpenCV SIFT
  /// descriptors have norm ~512; matches of one point across frames are typically < 200 apart).
  double noise_distance = 150.0;
  /// Beyond the paper: keep only features within near_body_px of the body position x(t) (a contact happens at
  /// the arm; the dispersed small circles of Figure 4(b) mostly do not).
  bool spatial_gate = true;
  double near_body_px = 80.0;  ///< [px], in (0, 1e5]
  /// Beyond the paper: drop keypoints whose size is < min_size_px [px] (the tiniest scales are the least
  /// repeatable), in [0, 1e4]; 0 disables the test.
  double min_size_px = 0.0;
  /// Beyond the paper: an emerged feature within body_distance (descriptor units) of a feature seen on the body
  /// while it moved freely (the members of the body clusters) is the arm's own appearance, visible in every
  /// image, and cannot tell a collision: dropped. In [0, 1e4]; 0 disables the test.
  double body_distance = 150.0;

  /// Throws ConfigError naming the first field out of range ("collision.filter.<field>").
  void validate() const;
};

/// Why filterEmerged() dropped a feature.
enum class DropReason {
  kTooSmall,     ///< size < min_size_px
  kFarFromBody,  ///< farther than near_body_px from x(t)
  kBodyUnknown,  ///< the spatial gate is on but no body position was given
  kNoise,        ///< within noise_distance of a noise-store descriptor
  kBodyFeature,  ///< within body_distance of a feature seen on the freely moving body
  kSeenBefore,   ///< seen at its place before, in a frame the arm left freely (SceneMemory)
};

/// "too_small", "far_from_body", "body_unknown", "noise", "body_feature", "seen_before".
std::string toString(DropReason reason);

/// One dropped feature.
struct DroppedFeature {
  int index = -1;  ///< into the after frame
  DropReason reason = DropReason::kNoise;
  /// The measured value that failed: size [px], distance to the body [px], nearest noise distance (descriptor
  /// units); NaN for kBodyUnknown.
  double value = 0.0;
};

/// The emerged features split into kept and dropped; both in the order of the input indices.
struct EmergedFilterResult {
  std::vector<int> kept;
  std::vector<DroppedFeature> dropped;
};

/// The after-frame keypoints that matched nothing in the previous frame (MatchResult::unmatched_after), the
/// red circles of the paper's Figure 4(a): the features that emerge in the transition.
/// @throws std::invalid_argument when the frame is malformed or an index is outside it.
std::vector<int> emergedFeatures(const vision::FeatureSet& after, const vision::MatchResult& match_result);

/// Filters emerged features. The checks run in order: size, spatial gate, seen before (`scene`, when given), noise
/// store, body features (the most expensive last); a feature is dropped for the first one it fails.
/// @param body_px x(t) [px]; std::nullopt when unknown (with spatial_gate on, every feature is then dropped with
///        kBodyUnknown)
/// @throws std::invalid_argument when the frame is malformed or an index is outside it; ConfigError when config
///         is out of range.
/// Cost: O(E * S * 128) for E indices and S stored noise features (NoiseFeatureStore::nearestDistance).
EmergedFilterResult filterEmerged(const vision::FeatureSet& after, const std::vector<int>& indices,
                                  const vision::NoiseFeatureStore& noise_store,
                                  const std::optional<Eigen::Vector2d>& body_px,
                                  const EmergedFilterConfig& config = EmergedFilterConfig(),
                                  const vision::NoiseFeatureStore* body_features = nullptr,
                                  const SceneMemory* scene = nullptr);

}  // namespace collision
}  // namespace visual_collision_learning

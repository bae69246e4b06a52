#pragma once

#include "visual_collision_learning/vision/feature_set.h"

#include <string>
#include <vector>

namespace visual_collision_learning {
namespace vision {

/// How a before-keypoint picks its after-keypoint among the candidates (see MatchParams::search_radius_px).
enum class MatchStrategy {
  kPlain,       ///< "plain": the candidate of least Euclidean descriptor distance, no check (the paper, §3.1)
  kRatio,       ///< "ratio": plain, kept only if nearest < ratio * second nearest (Lowe 2004)
  kMutual,      ///< "mutual": plain, kept only if the before-keypoint is also the after-keypoint's nearest
  kRatioMutual  ///< "ratio_mutual": both checks (recommended)
};

/// Parses "plain", "ratio", "mutual" or "ratio_mutual". @throws ConfigError naming "matching.strategy".
MatchStrategy parseMatchStrategy(const std::string& name);
/// The name parseMatchStrategy() accepts.
std::string toString(MatchStrategy strategy);

/// Matching parameters. Defaults are the recommended matcher: ratio + mutual within a bounded radius.
/// The paper's matcher is {strategy = kPlain, search_radius_px = 0}.
struct MatchParams {
  MatchStrategy strategy = MatchStrategy::kRatioMutual;
  /// Lowe's ratio: accept when d1 < ratio * d2 (d1, d2: nearest and second nearest descriptor distances
  /// among the candidates; a single candidate passes). In (0, 1]. Used by kRatio and kRatioMutual.
  double ratio = 0.8;
  /// Candidates of a before-keypoint at p are the after-keypoints within this distance of p [pixels]
  /// (found through a spatial grid, so the cost grows with the local density, not with the frame).
  /// <= 0 searches the whole frame (brute force, as the paper). Motion between frames must stay below it.
  double search_radius_px = 60.0;
  /// Geometric check: drop matches whose displacement exceeds this [pixels]; <= 0 disables it.
  double max_displacement_px = 0.0;
  /// Geometric check: drop a match whose displacement differs by more than consistency_tolerance_px from
  /// the component-wise median displacement of the other matches whose before-keypoints lie within
  /// consistency_radius_px; matches with fewer than consistency_min_neighbours such neighbours are kept.
  /// Off by default: it also trims true matches where a moving body borders a static background.
  bool consistency_check = false;
  double consistency_radius_px = 30.0;    ///< [pixels], > 0
  int consistency_min_neighbours = 3;     ///< >= 1
  double consistency_tolerance_px = 3.0;  ///< [pixels], > 0

  /// Guided second pass (beyond the paper): an unmatched before-keypoint is looked for again only within
  /// guided_radius_px of where its matched neighbours say it went (the median displacement of accepted
  /// matches within guided_neighbourhood_px), and taken if its descriptor is close enough. It recovers the
  /// keypoints whose descriptors changed too much for the ratio test but whose motion is plain.
  bool guided = false;
  double guided_neighbourhood_px = 40.0;  ///< [pixels], > 0
  int guided_min_neighbours = 3;          ///< >= 1
  double guided_radius_px = 3.0;          ///< [pixels], > 0
  double guided_max_distance = 300.0;     ///< largest descriptor distance accepted (SIFT units), > 0

  /// Throws ConfigError naming the first field out of range ("matching.<field>").
  void validate() const;
};

/// One accepted correspondence.
struct Match {
  int before = -1;        ///< index into the before FeatureSet
  int after = -1;         ///< index into the after FeatureSet
  float distance = 0.0f;  ///< Euclidean descriptor distance (descriptor units)
};

/// Result of matching a before frame against an after frame.
struct MatchResult {
  std::vector<Match> matches;         ///< sorted by before index; kPlain may map several to one after
  std::vector<int> unmatched_before;  ///< before indices without an accepted match, ascending
  std::vector<int> unmatched_after;   ///< after indices no accepted match points to, ascending
};

/// Matches SIFT descriptors between two consecutive frames. Deterministic; const and thread-safe.
class FeatureMatcher {
 public:
  /// @throws ConfigError when params are out of range.
  explicit FeatureMatcher(const MatchParams& params = MatchParams());

  /// @throws std::invalid_argument when either set is malformed (FeatureSet::validationError()).
  MatchResult match(const FeatureSet& before, const FeatureSet& after) const;

  const MatchParams& params() const { return params_; }

 private:
  MatchParams params_;
};

}  // namespace vision
}  // namespace visual_collision_learning

#pragma once

#include "visual_collision_learning/vision/body_result.h"
#include "visual_collision_learning/vision/feature_matcher.h"
#include "visual_collision_learning/vision/feature_set.h"
#include "visual_collision_learning/vision/mean_shift.h"

namespace visual_collision_learning {
namespace vision {

/// Everything the body detector needs; a nodelet reads it once and passes it in.
struct BodyDetectorConfig {
  MatchParams matching;        ///< default: ratio + mutual within 60 px
  MeanShiftParams mean_shift;  ///< default: flat kernel, h_v = 1.5 px, h_p = 50 px
  int min_cluster_size = 5;    ///< clusters smaller than this are never the body; in [1, 100000]
  double min_motion_px = 1.0;  ///< the body's mean |v| must exceed this [pixels]; in [0, 1000]
  /// Only matches that moved at least this much enter mean shift [pixels]; in [0, min_motion_px].
  /// The static background (most keypoints) can never be the body (Eq. 2 wants the largest motion), and
  /// leaving it out makes the clustering ~10x cheaper. 0 clusters every match, as the paper does.
  double motion_gate_px = 0.5;

  /// Throws ConfigError naming the first field out of range, e.g. "mean_shift.position_bandwidth_px".
  void validate() const;
};

/// Body detection of paper §3.1: match SIFT features before and after a motor command, cluster
/// [v_i; p_i] by mean shift (Eq. 1), pick the cluster of largest mean displacement (Eq. 2).
/// Const and thread-safe.
class BodyDetector {
 public:
  /// @throws ConfigError when the config is out of range.
  explicit BodyDetector(const BodyDetectorConfig& config = BodyDetectorConfig());

  /// Never throws for bad data: malformed feature sets (descriptor width not 128, row count not the
  /// keypoint count, non-finite coordinates), empty frames, too few matches or no motion give
  /// found = false with a reason; counts and unmatched indices are filled as far as they were computed.
  BodyResult detect(const FeatureSet& before, const FeatureSet& after) const;

  const BodyDetectorConfig& config() const { return config_; }

 private:
  BodyDetectorConfig config_;
  FeatureMatcher matcher_;
  MeanShift mean_shift_;
};

}  // namespace vision
}  // namespace visual_collision_learning

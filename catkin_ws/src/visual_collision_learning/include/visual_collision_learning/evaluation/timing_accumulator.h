#pragma once

#include "visual_collision_learning/common/json.h"

#include <map>
#include <string>
#include <vector>

namespace visual_collision_learning {
namespace evaluation {

/// The `timing` block of metrics.json: frames, the per-frame cost of the perception pipeline against bare SIFT
/// (medians [ms]), and each phase's wall time and command count as the driver last reported them.
class TimingAccumulator {
 public:
  /// One feature frame: SIFT and conversion [ms], of which OpenCV's bare detectAndCompute [ms].
  void addFrame(double processing_ms, double sift_ms) {
    feature_ms_.push_back(processing_ms);
    bare_sift_ms_.push_back(sift_ms);
  }
  /// One body observation of the primary matcher: matching, mean shift and selection [ms].
  void addBodyDetection(double processing_ms) { body_ms_.push_back(processing_ms); }
  /// A phase is done (a later report of the same phase replaces the earlier).
  void addPhase(const std::string& phase, double wall_s, int commands) { phases_[phase] = {wall_s, commands}; }

  /// {wall_s, frames, feature_extraction_ms, body_detection_ms, pipeline_ms (their sum), bare_sift_ms,
  /// pipeline_to_sift_ratio, phases.<name>.{wall_s, commands}} (phases by name).
  /// @param wall_s the run's wall time so far [s]
  Json block(double wall_s) const;

 private:
  struct Phase {
    double wall_s;
    int commands;
  };
  std::vector<double> feature_ms_, body_ms_, bare_sift_ms_;
  std::map<std::string, Phase> phases_;
};

}  // namespace evaluation
}  // namespace visual_collision_learning

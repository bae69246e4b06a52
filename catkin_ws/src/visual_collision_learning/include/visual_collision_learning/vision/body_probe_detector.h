#pragma once

#include "visual_collision_learning/vision/body_detector.h"
#include "visual_collision_learning/vision/body_result.h"
#include "visual_collision_learning/vision/command_frame_pairer.h"
#include "visual_collision_learning/vision/feature_set.h"

#include <cstddef>
#include <string>
#include <vector>

namespace visual_collision_learning {
namespace vision {

/// Everything BodyProbeDetector needs; a nodelet reads it once and passes it in.
struct BodyProbeDetectorConfig {
  BodyDetectorConfig primary;  ///< the configured detector: its bodies are the `body` topic and feed the noise store
  /// Detectors with other matchers, run on the same probes to be measured beside the primary one.
  std::vector<BodyDetectorConfig> compare;
  /// A command is a body probe when it moves no joint by more than this [rad], in (0, pi]. Larger commands
  /// reposition the arm and change the view too much.
  double max_joint_step_rad = 0.35;

  /// Throws ConfigError naming the first field out of range ("max_joint_step", or a detector's field prefixed
  /// "compare[k]." for the k-th compared one).
  void validate() const;
};

/// One detector's body for one probe.
struct ProbeDetection {
  BodyResult body;
  std::string matcher;         ///< the detector's matching strategy (toString(MatchStrategy))
  double processing_ms = 0.0;  ///< wall time of BodyDetector::detect: matching, mean shift, selection [ms]
};

/// The body detection of the paper's §3.1 over a stream of commands: which paired commands are probes, and the
/// body of each probe by the primary detector and by every compared one. Const and thread-safe.
class BodyProbeDetector {
 public:
  /// @throws ConfigError when the config is out of range.
  explicit BodyProbeDetector(const BodyProbeDetectorConfig& config);

  /// False when the command moves a joint by more than max_joint_step_rad (max_k |dq_commanded_k| > it), else
  /// true (also for a NaN, which exceeds nothing).
  bool isProbe(const StepInfo& step) const;

  /// 1 + the number of compared detectors.
  std::size_t detectorCount() const { return 1 + compare_.size(); }

  /// The body of the frames before and after a probe by detector `k`: 0 is the primary one, 1.. the compared
  /// ones in config order. One detector a call, so that a caller may publish a body before the next one runs.
  /// Never throws for bad data (see BodyDetector::detect). @throws std::out_of_range when k >= detectorCount().
  ProbeDetection detect(std::size_t k, const FeatureSet& before, const FeatureSet& after) const;

  const BodyProbeDetectorConfig& config() const { return config_; }

 private:
  BodyProbeDetectorConfig config_;
  BodyDetector primary_;
  std::vector<BodyDetector> compare_;
};

}  // namespace vision
}  // namespace visual_collision_learning

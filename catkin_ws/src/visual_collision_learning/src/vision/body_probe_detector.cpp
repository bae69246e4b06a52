#include "visual_collision_learning/vision/body_probe_detector.h"

#include "visual_collision_learning/vision/config_error.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace visual_collision_learning {
namespace vision {

void BodyProbeDetectorConfig::validate() const {
  primary.validate();
  for (std::size_t k = 0; k < compare.size(); ++k) {
    try {
      compare[k].validate();
    } catch (const ConfigError& e) {
      throw ConfigError("compare[" + std::to_string(k) + "]." + e.parameter(),
                        std::string(e.what()).substr(e.parameter().size() + 2));
    }
  }
  if (!(max_joint_step_rad > 0.0 && max_joint_step_rad <= M_PI)) {
    throw ConfigError("max_joint_step", mustBe("in (0, pi] [rad]", max_joint_step_rad));
  }
}

BodyProbeDetector::BodyProbeDetector(const BodyProbeDetectorConfig& config)
    : config_((config.validate(), config)), primary_(config.primary) {
  compare_.reserve(config.compare.size());
  for (const BodyDetectorConfig& c : config.compare) compare_.emplace_back(c);
}

bool BodyProbeDetector::isProbe(const StepInfo& step) const {
  return !(step.dq_commanded.cwiseAbs().maxCoeff() > config_.max_joint_step_rad);
}

ProbeDetection BodyProbeDetector::detect(std::size_t k, const FeatureSet& before, const FeatureSet& after) const {
  if (k >= detectorCount()) {
    throw std::out_of_range("BodyProbeDetector::detect: detector " + std::to_string(k) + " of " +
                            std::to_string(detectorCount()));
  }
  const BodyDetector& detector = k == 0 ? primary_ : compare_[k - 1];
  ProbeDetection out;
  const auto start = std::chrono::steady_clock::now();
  out.body = detector.detect(before, after);
  out.processing_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  out.matcher = toString(detector.config().matching.strategy);
  return out;
}

}  // namespace vision
}  // namespace visual_collision_learning

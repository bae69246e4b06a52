#pragma once

#include "visual_collision_learning/experiment/body_acquisition_plan.h"
#include "visual_collision_learning/experiment/phase.h"

namespace visual_collision_learning {
namespace experiment {

/// Paper §3.1, §4.2: at P random postures of the obstacle-free workspace, one small random command each;
/// the body detector finds the body in every before/after pair. Probes are labelled "body_acquisition".
class BodyAcquisitionPhase : public Phase {
 public:
  /// This many probes in a row without a body observation end the phase with a PortError: the detector is gone.
  static constexpr int kMaxMissingBodies = 5;
  struct Config {
    int poses = 0;            ///< P (the paper: 116), in [1, 100000]
    double min_step = 0;      ///< smallest |dq| of a probe [rad]
    double max_step = 0;      ///< largest |dq| of a probe [rad]
    double body_timeout = 0;  ///< wait for a probe's body observation [s], > 0
  };
  explicit BodyAcquisitionPhase(const Config& config) : config_(config) {}
  void run(PhaseContext& context) override;

 private:
  Config config_;
};

/// Reads poses, min_step, max_step, body_timeout (all required). @throws ConfigError naming the key.
std::unique_ptr<Phase> makeBodyAcquisitionPhase(ConfigSource& config);

}  // namespace experiment
}  // namespace visual_collision_learning

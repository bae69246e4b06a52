#include "visual_collision_learning/experiment/phases/body_acquisition_phase.h"

#include "visual_collision_learning/common/config_error.h"
#include "visual_collision_learning/experiment/missing_observations.h"
#include "visual_collision_learning/experiment/observation_window.h"
#include "visual_collision_learning/experiment/progress_rate.h"

#include <cstdio>

namespace visual_collision_learning {
namespace experiment {

std::unique_ptr<Phase> makeBodyAcquisitionPhase(ConfigSource& config) {
  BodyAcquisitionPhase::Config c;
  c.poses = config.integer("poses", 1, 100000);
  c.min_step = config.number("min_step");
  c.max_step = config.number("max_step");
  if (!(c.min_step > 0 && c.min_step <= c.max_step && c.max_step <= 0.5)) {
    throw ConfigError(config.fullName("min_step"), "and max_step: need 0 < min_step <= max_step <= 0.5 rad");
  }
  c.body_timeout = config.number("body_timeout");
  if (!(c.body_timeout > 0)) throw ConfigError(config.fullName("body_timeout"), mustBe("> 0 s", c.body_timeout));
  return std::make_unique<BodyAcquisitionPhase>(c);
}

void BodyAcquisitionPhase::run(PhaseContext& context) {
  BodyAcquisitionParams params;
  const JointLimits limits = context.arm.jointLimits();
  params.q_min = {limits.q_min[0], limits.q_min[1]};
  params.q_max = {limits.q_max[0], limits.q_max[1]};
  params.poses = config_.poses;
  params.min_step = config_.min_step;
  params.max_step = config_.max_step;
  params.seed = context.seed;
  try {
    params.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError("body_acquisition", std::string(e.what()) + " (for this arm's joint limits)");
  }
  const std::vector<BodyProbe> plan = makeBodyAcquisitionPlan(params);
  clearWorkspace(context);  // the phase runs in the obstacle-free workspace
  const auto total = static_cast<std::uint32_t>(plan.size());
  Progress progress{"body_acquisition", "body_acquisition", 0, total, 0, false};
  context.progress.report(progress);
  std::uint32_t found = 0;
  ObservationWindow window(context.commands_in_flight);  // open loop: the plan is made in advance
  const ProgressRate pace(context.progress);
  MissingObservations missing("body_acquisition", "body observation (body)",
                              "the body detector running, and pairing its frames with arm/step", kMaxMissingBodies);
  for (std::uint32_t i = 0; i < total; ++i) {
    window.beforeSend();
    context.arm.move(plan[i].posture, ArmPort::Mode::kAbsolute);
    window.sent();
    window.beforeSend();
    const ArmStep probe = context.arm.move(plan[i].displacement, ArmPort::Mode::kRelative);
    window.observe([&, id = probe.id]() {
      const std::optional<BodySighting> body = context.perception.body(id, config_.body_timeout);
      missing.record(context.progress, id, body.has_value(), config_.body_timeout);
      found += body && body->found ? 1 : 0;
      ++progress.index;
      progress.probe_id = id;
      context.progress.report(progress);
      if (progress.index % 10 == 0 || progress.index == total) {
        char line[160];
        std::snprintf(line, sizeof(line), "[body_acquisition] %u/%u probes, body found in %.1f%%%s", progress.index,
                      total, 100.0 * found / progress.index, pace.suffix(progress.index, total).c_str());
        context.progress.info(line);
      }
    });
  }
  window.drain();
  missing.summarise(context.progress);
  progress.probe_id = 0;
  progress.phase_done = true;
  context.progress.report(progress);
}

}  // namespace experiment
}  // namespace visual_collision_learning

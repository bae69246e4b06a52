#include "visual_collision_learning/experiment/phases/reaching_phase.h"

#include "visual_collision_learning/common/config_error.h"
#include "visual_collision_learning/experiment/obstacle_layout.h"

#include <cmath>
#include <cstdio>

namespace visual_collision_learning {
namespace experiment {

ReachingPhase::Config readReachingConfig(ConfigSource& config) {
  ReachingPhase::Config c;
  auto fraction = [&](const std::string& key) {
    const std::vector<double> v = config.numbers(key, 2);
    const Eigen::Vector2d f(v[0], v[1]);
    if (!(f.minCoeff() >= 0 && f.maxCoeff() <= 1)) {
      throw ConfigError(config.fullName(key), "fractions of the joint range must be in [0, 1]");
    }
    return f;
  };
  c.demo_start = fraction("demo_start");
  c.demo_target = fraction("demo_target");
  c.trials = config.integer("trials", 0, 10000);
  c.margin = config.number("margin");
  if (!(c.margin >= 0 && c.margin < 0.5)) throw ConfigError(config.fullName("margin"), mustBe("in [0, 0.5)", c.margin));
  c.min_separation = config.number("min_separation");
  if (!(c.min_separation >= 0 && c.min_separation < M_PI)) {
    throw ConfigError(config.fullName("min_separation"), mustBe("in [0, pi) rad", c.min_separation));
  }
  c.max_steps = config.integer("max_steps", 0, 100000);
  c.goal_timeout = config.number("goal_timeout");
  if (!(c.goal_timeout > 0)) throw ConfigError(config.fullName("goal_timeout"), mustBe("> 0 s", c.goal_timeout));
  c.body_timeout = config.number("body_timeout");
  if (!(c.body_timeout > 0)) throw ConfigError(config.fullName("body_timeout"), mustBe("> 0 s", c.body_timeout));
  return c;
}

std::unique_ptr<Phase> makeReachingPhase(ConfigSource& config) {
  return std::make_unique<ReachingPhase>(readReachingConfig(config));
}

double uniformDraw(std::mt19937& rng, double lo, double hi) {
  return lo + (static_cast<double>(rng()) / 4294967296.0) * (hi - lo);
}

void checkSeparationFits(const JointLimits& limits, const ReachingPhase::Config& config) {
  const double diagonal = (1.0 - 2.0 * config.margin) * (limits.q_max - limits.q_min).norm();
  if (!(diagonal > config.min_separation)) {
    char problem[200];
    std::snprintf(problem, sizeof(problem), "%.3f rad does not fit between postures %.3f of the joint range inside "
                  "the limits (at most %.3f rad apart)", config.min_separation, config.margin, diagonal);
    throw ConfigError("min_separation", problem);
  }
}

std::pair<Eigen::Vector2d, Eigen::Vector2d> drawTrialPostures(std::mt19937& rng, const JointLimits& limits,
                                                              const ReachingPhase::Config& config) {
  checkSeparationFits(limits, config);
  const Eigen::Vector2d inset = config.margin * (limits.q_max - limits.q_min);
  const Eigen::Vector2d lo = limits.q_min + inset, hi = limits.q_max - inset;
  auto draw = [&]() {
    // Sequenced: the order in which arguments are evaluated is unspecified, and the draws must be the same anywhere.
    const double q1 = uniformDraw(rng, lo[0], hi[0]);
    return Eigen::Vector2d(q1, uniformDraw(rng, lo[1], hi[1]));
  };
  for (int k = 0; k < ReachingPhase::kMaxDraws; ++k) {
    const Eigen::Vector2d target = draw();
    const Eigen::Vector2d start = draw();
    if ((target - start).norm() >= config.min_separation) return {target, start};
  }
  throw ConfigError("min_separation", "no two postures " + std::to_string(config.min_separation) + " rad apart in " +
                                          std::to_string(ReachingPhase::kMaxDraws) + " draws: lower it or the margin");
}

std::optional<Eigen::Vector2d> observeTargetPixel(PhaseContext& context, const Eigen::Vector2d& posture,
                                                  double timeout_s) {
  const ArmStep step = context.arm.move(posture, ArmPort::Mode::kAbsolute);
  const std::optional<BodySighting> body = context.perception.trackedBody(step.id, timeout_s);
  if (!body || !body->found) return std::nullopt;
  return body->position;
}

ReachOutcome sendReachGoal(PhaseContext& context, Progress& progress, const std::string& probe_set,
                           const Eigen::Vector2d& target_px, const ReachingPhase::Config& config,
                           const ProgressRate& pace) {
  const ReachOutcome outcome =
      context.reach->reach(target_px, static_cast<std::uint32_t>(config.max_steps), config.goal_timeout);
  ++progress.index;
  progress.probe_set = probe_set;
  progress.probe_id = 0;
  context.progress.report(progress);
  char line[400];
  const std::string blocked = (outcome.blocked > 0 ? ", " + std::to_string(outcome.blocked) + " blocked" : "") +
                              pace.suffix(progress.index, progress.total);
  if (outcome.success) {
    std::snprintf(line, sizeof(line), "%s %u/%u: success in %u steps (shortest %u)%s", progress.phase.c_str(),
                  progress.index, progress.total, outcome.steps, outcome.shortest_steps, blocked.c_str());
  } else {
    std::snprintf(line, sizeof(line), "%s %u/%u: failed after %u steps (shortest %u)%s: %s", progress.phase.c_str(),
                  progress.index, progress.total, outcome.steps, outcome.shortest_steps, blocked.c_str(),
                  outcome.reason.empty() ? "no reason given" : outcome.reason.c_str());
  }
  context.progress.info(line);
  return outcome;
}

void ReachingPhase::run(PhaseContext& context) {
  if (!context.reach) throw PortError("reaching needs the planner's reach action (GridPlanner)");
  const JointLimits limits = context.arm.jointLimits();
  if (config_.trials > 0) checkSeparationFits(limits, config_);
  std::mt19937 rng(context.seed * 2654435761u + 211u);
  clearWorkspace(context);
  Progress progress{"reaching", "reaching", 0, static_cast<std::uint32_t>(1 + config_.trials), 0, false};
  context.progress.report(progress);
  const ProgressRate pace(context.progress);

  const std::optional<Eigen::Vector2d> demo_px =
      observeTargetPixel(context, postureAtFraction(limits, config_.demo_target), config_.body_timeout);
  if (!demo_px) {
    throw PortError("no tracked body (body/tracked) at the demo's target posture within " +
                    std::to_string(config_.body_timeout) + " s: is the body tracker running with a model?");
  }
  context.arm.move(postureAtFraction(limits, config_.demo_start), ArmPort::Mode::kAbsolute);
  int successes = sendReachGoal(context, progress, "reaching", *demo_px, config_, pace).success ? 1 : 0;

  int missing_in_a_row = 0;
  for (int k = 0; k < config_.trials;) {
    const auto [target, start] = drawTrialPostures(rng, limits, config_);
    const std::optional<Eigen::Vector2d> target_px = observeTargetPixel(context, target, config_.body_timeout);
    if (!target_px) {
      char line[200];
      std::snprintf(line, sizeof(line), "reaching: no tracked body (body/tracked) at target posture (%.3f, %.3f) rad "
                    "within %.1f s; drawing another", target[0], target[1], config_.body_timeout);
      context.progress.warn(line);
      if (++missing_in_a_row >= kMaxMissingBodies) {
        throw PortError("no tracked body (body/tracked) at " + std::to_string(missing_in_a_row) +
                        " target postures in a row: is the body tracker running with a model?");
      }
      continue;
    }
    missing_in_a_row = 0;
    context.arm.move(start, ArmPort::Mode::kAbsolute);
    successes += sendReachGoal(context, progress, "reaching", *target_px, config_, pace).success ? 1 : 0;
    ++k;
  }
  context.progress.info("[reaching] " + std::to_string(successes) + "/" + std::to_string(progress.total) +
                        " goals reached (the demo and " + std::to_string(config_.trials) + " trials)");
  progress.phase_done = true;
  context.progress.report(progress);
}

}  // namespace experiment
}  // namespace visual_collision_learning

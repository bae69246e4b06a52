#include "visual_collision_learning/experiment/phases/jacobian_learning_phase.h"

#include "visual_collision_learning/common/config_error.h"
#include "visual_collision_learning/experiment/body_acquisition_plan.h"
#include "visual_collision_learning/experiment/jacobian_sweep.h"
#include "visual_collision_learning/experiment/missing_observations.h"
#include "visual_collision_learning/experiment/observation_window.h"
#include "visual_collision_learning/experiment/progress_rate.h"

#include <cmath>
#include <cstdio>
#include <random>

namespace visual_collision_learning {
namespace experiment {

std::unique_ptr<Phase> makeJacobianLearningPhase(ConfigSource& config) {
  JacobianLearningPhase::Config c;
  const std::vector<double> dq = config.numbers("dq", 2);
  c.dq = Eigen::Vector2d(dq[0], dq[1]);
  if (!(c.dq.minCoeff() > 0 && c.dq.maxCoeff() < 0.5)) {
    throw ConfigError(config.fullName("dq"), "test displacements must be in (0, 0.5) rad");
  }
  c.chained = config.flag("chained");
  c.held_out = config.integer("held_out", 0, 10000);
  c.sequence = config.integer("sequence", 0, 10000);
  const std::vector<double> step = config.numbers("held_out_step", 2);
  c.min_step = step[0];
  c.max_step = step[1];
  if (!(c.min_step > 0 && c.min_step <= c.max_step && c.max_step <= 0.5)) {
    throw ConfigError(config.fullName("held_out_step"), "need [min, max] with 0 < min <= max <= 0.5 rad");
  }
  c.body_timeout = config.number("body_timeout");
  if (!(c.body_timeout > 0)) throw ConfigError(config.fullName("body_timeout"), mustBe("> 0 s", c.body_timeout));
  c.grid_timeout = config.number("grid_timeout");
  if (!(c.grid_timeout > 0)) throw ConfigError(config.fullName("grid_timeout"), mustBe("> 0 s", c.grid_timeout));
  return std::make_unique<JacobianLearningPhase>(c);
}

std::vector<Eigen::Vector2d> makeCommandSequence(const Eigen::Vector2d& start, const JointLimits& limits, int count,
                                                 double min_step, double max_step, std::uint32_t seed) {
  std::mt19937 rng(seed);
  auto unit = [&rng]() { return static_cast<double>(rng()) / 4294967296.0; };  // [0, 1)
  std::vector<Eigen::Vector2d> commands;
  Eigen::Vector2d q = start;
  for (int k = 0; k < count; ++k) {
    const double angle = 2.0 * M_PI * unit();
    const double length = min_step + unit() * (max_step - min_step);
    Eigen::Vector2d dq = Eigen::Vector2d(std::cos(angle), std::sin(angle)) * length;
    for (int i = 0; i < 2; ++i) {
      if (q[i] + dq[i] > limits.q_max[i] || q[i] + dq[i] < limits.q_min[i]) dq[i] = -dq[i];
    }
    q += dq;
    commands.push_back(dq);
  }
  return commands;
}

namespace {

bool inside(const JointLimits& outer, const jacobian::JacobianGridSpec& grid) {
  return (grid.q_min - outer.q_min).minCoeff() >= -1e-9 && (outer.q_max - grid.q_max).minCoeff() >= -1e-9;
}

}  // namespace

void JacobianLearningPhase::run(PhaseContext& context) {
  const JointLimits limits = context.arm.jointLimits();
  // The sweep visits the nodes of the grid the estimator announces: one definition of the grid.
  const jacobian::JacobianGridSpec grid = context.perception.jacobianGrid(config_.grid_timeout);
  if (!inside(limits, grid)) {
    throw ConfigError("jacobian_learning", "the estimator's grid range exceeds the arm's joint limits: its nodes "
                                           "cannot be reached (check the estimator's joint limits)");
  }
  clearWorkspace(context);
  const std::vector<SweepMove> sweep = makeJacobianSweep(grid, config_.dq, config_.chained);
  const auto nodes = static_cast<std::uint32_t>(grid.cellCount());
  std::uint32_t tests = 0;
  for (const SweepMove& m : sweep) tests += m.test ? 1 : 0;
  const auto total = tests + static_cast<std::uint32_t>(config_.held_out + config_.sequence);
  Progress progress{"jacobian_learning", "jacobian_learning", 0, total, 0, false};
  context.progress.report(progress);
  // Open loop: no command depends on what the learners make of the last one.
  ObservationWindow window(context.commands_in_flight);
  // Consecutive probes without the learners' body: a tracker without a model (body acquisition neither ran nor was
  // loaded) would otherwise cost a timeout at each of hundreds of probes.
  MissingObservations missing("jacobian_learning",
                              "observation of the learners' body (body/tracked; body with body_source: cluster)",
                              "the body tracker running with a model (run body_acquisition first, or give "
                              "body_tracker/load_model)",
                              kMaxMissingBodies);
  auto move = [&](const Eigen::Vector2d& q, ArmPort::Mode mode) {
    window.beforeSend();
    context.arm.move(q, mode);
    window.sent();
  };
  auto probe = [&](const std::string& set, const Eigen::Vector2d& q, ArmPort::Mode mode) {
    window.beforeSend();
    const ArmStep step = context.arm.move(q, mode);
    window.observe([&, set, id = step.id]() {
      missing.record(context.progress, id, context.perception.trackedBody(id, config_.body_timeout).has_value(),
                     config_.body_timeout);
      ++progress.index;
      progress.probe_set = set;
      progress.probe_id = id;
      context.progress.report(progress);
    });
  };
  std::vector<bool> tested(nodes, false);
  std::uint32_t nodes_tested = 0;
  const ProgressRate pace(context.progress);  // over the sweep's commands: the tests are not evenly spread over them
  for (const SweepMove& m : sweep) {
    if (!m.test) {
      move(m.q, m.mode);
      continue;
    }
    probe("jacobian_learning", m.q, m.mode);
    if (!tested[grid.index(m.i, m.j)]) {
      tested[grid.index(m.i, m.j)] = true;
      if (++nodes_tested % static_cast<std::uint32_t>(grid.n2) == 0 || nodes_tested == nodes) {
        char line[200];
        const auto sent = static_cast<std::uint32_t>(&m - sweep.data() + 1);
        std::snprintf(line, sizeof(line), "[jacobian_learning] %u/%u grid postures tested, %u commands sent of %zu%s",
                      nodes_tested, nodes, sent, sweep.size(),
                      pace.suffix(sent, static_cast<std::uint32_t>(sweep.size())).c_str());
        context.progress.info(line);
      }
    }
  }
  // Held-out commands: random postures off the grid, random small displacements, never learned from.
  BodyAcquisitionParams held;
  held.q_min = {limits.q_min[0], limits.q_min[1]};
  held.q_max = {limits.q_max[0], limits.q_max[1]};
  held.poses = std::max(1, config_.held_out);
  held.min_step = config_.min_step;
  held.max_step = config_.max_step;
  held.seed = context.seed * 7919u + 17u;
  const std::vector<BodyProbe> plan = makeBodyAcquisitionPlan(held);
  for (int k = 0; k < config_.held_out; ++k) {
    move(plan[k].posture, ArmPort::Mode::kAbsolute);
    probe("jacobian_prediction", plan[k].displacement, ArmPort::Mode::kRelative);
  }
  if (config_.held_out > 0) context.progress.info("[jacobian_learning] " + std::to_string(config_.held_out) + " held-out commands done");
  // The chained sequence starts where the last held-out plan's first posture would put it: a fresh posture.
  if (config_.sequence > 0) {
    held.poses = 1;
    held.seed = context.seed * 104729u + 29u;
    const Eigen::Vector2d start = makeBodyAcquisitionPlan(held)[0].posture;
    move(start, ArmPort::Mode::kAbsolute);
    for (const Eigen::Vector2d& dq :
         makeCommandSequence(start, limits, config_.sequence, config_.min_step, config_.max_step, held.seed + 1)) {
      probe("jacobian_sequence", dq, ArmPort::Mode::kRelative);
    }
    context.progress.info("[jacobian_learning] " + std::to_string(config_.sequence) + " chained commands done");
  }
  window.drain();
  missing.summarise(context.progress);
  progress.probe_set = "jacobian_learning";
  progress.probe_id = 0;
  progress.phase_done = true;
  context.progress.report(progress);
}

}  // namespace experiment
}  // namespace visual_collision_learning

#include "visual_collision_learning/experiment/phases/avoidance_phase.h"

#include "visual_collision_learning/common/config_error.h"
#include "visual_collision_learning/experiment/obstacle_layout.h"
#include "visual_collision_learning/sim/arm_kinematics.h"
#include "visual_collision_learning/sim/collision_world.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <optional>
#include <vector>

namespace visual_collision_learning {
namespace experiment {

std::unique_ptr<Phase> makeAvoidancePhase(ConfigSource& config) {
  AvoidancePhase::Config c;
  c.goals = readReachingConfig(config);
  c.clearance = config.number("clearance");
  if (!(c.clearance >= 0 && c.clearance < 0.1)) {
    throw ConfigError(config.fullName("clearance"), mustBe("in [0, 0.1) m", c.clearance));
  }
  c.path_clearance = config.number("path_clearance");
  if (!(c.path_clearance >= 0 && c.path_clearance <= c.clearance)) {
    throw ConfigError(config.fullName("path_clearance"),
                      mustBe("in [0, clearance] = [0, " + std::to_string(c.clearance) + "] m", c.path_clearance));
  }
  c.line_step = config.number("line_step");
  if (!(c.line_step > 0 && c.line_step <= 0.1)) {
    throw ConfigError(config.fullName("line_step"), mustBe("in (0, 0.1] rad", c.line_step));
  }
  c.min_crossing = config.number("min_crossing");
  if (!(c.min_crossing > 0 && c.min_crossing <= 1)) {
    throw ConfigError(config.fullName("min_crossing"), mustBe("in (0, 1] rad", c.min_crossing));
  }
  c.grid_step = config.number("grid_step");
  if (!(c.grid_step > 0 && c.grid_step <= 0.2)) {
    throw ConfigError(config.fullName("grid_step"), mustBe("in (0, 0.2] rad", c.grid_step));
  }
  return std::make_unique<AvoidancePhase>(c);
}

namespace {

sim::Box toBox(const ObstaclePlacement& placement) {
  sim::Box box;
  box.name = placement.name;
  box.pose = Eigen::Translation3d(placement.position) * Eigen::AngleAxisd(placement.yaw, Eigen::Vector3d::UnitZ());
  box.size = placement.size;
  return box;
}

/// The joint space with the box, from ground truth: which postures are clear of it, which straight paths hit it,
/// and which postures are connected through free space (components of a joint grid, labelled once).
class CrossingMap {
 public:
  CrossingMap(const sim::SceneConfig& scene, const ObstaclePlacement& box, const JointLimits& limits,
              const AvoidancePhase::Config& config)
      : kinematics_(scene.arm), world_(kinematics_), limits_(limits), config_(config) {
    world_.setObstacles({toBox(box)});
    const Eigen::Vector2d range = limits.q_max - limits.q_min;
    n1_ = static_cast<int>(std::floor(range[0] / config.grid_step + 1e-9)) + 1;
    n2_ = static_cast<int>(std::floor(range[1] / config.grid_step + 1e-9)) + 1;
    labelComponents();
  }
  CrossingMap(const CrossingMap&) = delete;
  CrossingMap& operator=(const CrossingMap&) = delete;

  /// [m] between the arm at q and the box.
  double distance(const Eigen::Vector2d& q) { return world_.distances(q).at(0); }
  bool clear(const Eigen::Vector2d& q) { return distance(q) >= config_.clearance; }

  /// How much of the straight joint path from a to b runs through the box [rad], sampled every line_step at most.
  double lengthInside(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / config_.line_step)));
    int inside = 0;
    for (int k = 0; k <= n; ++k) inside += world_.check(a + (b - a) * (static_cast<double>(k) / n)).in_contact ? 1 : 0;
    return inside * (b - a).norm() / n;
  }
  bool crosses(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return lengthInside(a, b) >= config_.min_crossing;
  }

  /// Whether the grid nodes nearest to a and b are free and in one component.
  bool connected(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
    const int la = label_[static_cast<std::size_t>(node(a))], lb = label_[static_cast<std::size_t>(node(b))];
    return la >= 0 && la == lb;
  }

 private:
  int node(const Eigen::Vector2d& q) const {
    const Eigen::Vector2d f = (q - limits_.q_min) / config_.grid_step;
    const int i = std::clamp(static_cast<int>(std::lround(f[0])), 0, n1_ - 1);
    const int j = std::clamp(static_cast<int>(std::lround(f[1])), 0, n2_ - 1);
    return i + n1_ * j;
  }

  void labelComponents() {
    std::vector<bool> free(static_cast<std::size_t>(n1_ * n2_));
    for (int j = 0; j < n2_; ++j) {
      for (int i = 0; i < n1_; ++i) {
        const Eigen::Vector2d q = limits_.q_min + config_.grid_step * Eigen::Vector2d(i * 1.0, j * 1.0);
        free[static_cast<std::size_t>(i + n1_ * j)] = distance(q) >= config_.path_clearance;
      }
    }
    // Four neighbours, not eight: a diagonal step between two blocked cells could cut a corner of the box.
    label_.assign(free.size(), -1);
    int components = 0;
    for (int seed = 0; seed < n1_ * n2_; ++seed) {
      if (!free[static_cast<std::size_t>(seed)] || label_[static_cast<std::size_t>(seed)] >= 0) continue;
      std::deque<int> queue{seed};
      label_[static_cast<std::size_t>(seed)] = components;
      while (!queue.empty()) {
        const int cell = queue.front();
        queue.pop_front();
        const int i = cell % n1_, j = cell / n1_;
        const int neighbours[4][2] = {{i + 1, j}, {i - 1, j}, {i, j + 1}, {i, j - 1}};
        for (const auto& [ni, nj] : neighbours) {
          if (ni < 0 || nj < 0 || ni >= n1_ || nj >= n2_) continue;
          const auto next = static_cast<std::size_t>(ni + n1_ * nj);
          if (free[next] && label_[next] < 0) {
            label_[next] = components;
            queue.push_back(static_cast<int>(next));
          }
        }
      }
      ++components;
    }
  }

  sim::ArmKinematics kinematics_;
  sim::CollisionWorld world_;  // holds a reference to kinematics_: declared after it
  JointLimits limits_;
  AvoidancePhase::Config config_;
  int n1_ = 0, n2_ = 0;
  std::vector<int> label_;  ///< component of each free node, -1 for a blocked one
};

struct Goal {
  Eigen::Vector2d start = Eigen::Vector2d::Zero();      ///< [rad]
  Eigen::Vector2d target_px = Eigen::Vector2d::Zero();  ///< [px]
  std::string probe_set;
};

std::string posture(const Eigen::Vector2d& q) {
  char text[64];
  std::snprintf(text, sizeof(text), "(%.3f, %.3f) rad", q[0], q[1]);
  return text;
}

}  // namespace

void AvoidancePhase::run(PhaseContext& context) {
  if (!context.reach) throw PortError("avoidance needs the planner's reach action (GridPlanner)");
  if (!context.scene) {
    throw PortError("avoidance needs the scene port: it places the box and lays out trials that cross it from the "
                    "scene (on a real arm a person would place the box, but nothing could check the trials)");
  }
  const ReachingPhase::Config& goals_config = config_.goals;
  const JointLimits limits = context.arm.jointLimits();
  if (goals_config.trials > 0) checkSeparationFits(limits, goals_config);
  std::mt19937 rng(context.seed * 2654435761u + 307u);
  const Eigen::Vector2d place = context.scene->description().test_box.place_b;  // collision_learning's place B
  const ObstaclePlacement box = testBoxAt(context.scene->description(), postureAtFraction(limits, place), "box_avoidance");
  CrossingMap map(context.scene->description(), box, limits, config_);

  const Eigen::Vector2d demo_start = postureAtFraction(limits, goals_config.demo_start);
  const Eigen::Vector2d demo_target = postureAtFraction(limits, goals_config.demo_target);
  for (const auto& [key, q] : {std::make_pair("demo_start", demo_start), std::make_pair("demo_target", demo_target)}) {
    if (!map.clear(q)) {
      char problem[200];
      std::snprintf(problem, sizeof(problem), "%s is %.4f m from the box at place (%.2f, %.2f), need %.4f m",
                    posture(q).c_str(), map.distance(q), place[0], place[1], config_.clearance);
      throw ConfigError(std::string("avoidance/") + key, problem);
    }
  }
  const bool demo_crosses = map.crosses(demo_start, demo_target);
  const bool demo_connected = map.connected(demo_start, demo_target);
  if (!demo_crosses) context.progress.warn("avoidance: the demo's straight joint path (nearly) misses the box");
  if (!demo_connected) context.progress.warn("avoidance: the box cuts the demo's target off from its start");
  char line[300];
  std::snprintf(line, sizeof(line), "[avoidance] box at (%.3f, %.3f) m, place (%.2f, %.2f); %.3f rad of the demo's "
                "straight path runs through it", box.position.x(), box.position.y(), place[0], place[1],
                map.lengthInside(demo_start, demo_target));
  context.progress.info(line);

  // Every target pixel first, with the workspace clear: the body must be seen where the box will not hide it.
  clearWorkspace(context);
  Progress progress{"avoidance", "avoidance", 0, static_cast<std::uint32_t>(1 + goals_config.trials), 0, false};
  context.progress.report(progress);
  std::vector<Goal> goals;
  const std::optional<Eigen::Vector2d> demo_px = observeTargetPixel(context, demo_target, goals_config.body_timeout);
  if (!demo_px) {
    throw PortError("no tracked body (body/tracked) at the demo's target posture within " +
                    std::to_string(goals_config.body_timeout) + " s: is the body tracker running with a model?");
  }
  goals.push_back({demo_start, *demo_px, "avoidance"});
  const int max_attempts = kAttemptsPerTrial * std::max(1, goals_config.trials);
  int attempts = 0, missing_in_a_row = 0;
  while (static_cast<int>(goals.size()) < 1 + goals_config.trials) {
    if (++attempts > max_attempts) {
      char problem[300];
      std::snprintf(problem, sizeof(problem), "the box at place (%.2f, %.2f) leaves no crossing trials: %zu of %d "
                    "in %d draws had start and target clear of it, a straight path through it and a way round it",
                    place[0], place[1], goals.size() - 1, goals_config.trials, max_attempts);
      throw ConfigError("scene/test_box/place_b", problem);
    }
    const auto [target, start] = drawTrialPostures(rng, limits, goals_config);
    // Cheapest test first: two distances, then the line, then a look-up in the labelled grid.
    if (!map.clear(target) || !map.clear(start) || !map.crosses(start, target) || !map.connected(start, target)) {
      continue;
    }
    const std::optional<Eigen::Vector2d> target_px = observeTargetPixel(context, target, goals_config.body_timeout);
    if (!target_px) {
      context.progress.warn("avoidance: no tracked body (body/tracked) at target posture " + posture(target) +
                            " within " + std::to_string(goals_config.body_timeout) + " s; drawing another");
      if (++missing_in_a_row >= ReachingPhase::kMaxMissingBodies) {
        throw PortError("no tracked body (body/tracked) at " + std::to_string(missing_in_a_row) +
                        " target postures in a row: is the body tracker running with a model?");
      }
      continue;
    }
    missing_in_a_row = 0;
    goals.push_back({start, *target_px, "avoidance"});
  }
  context.progress.info("[avoidance] " + std::to_string(goals_config.trials) + " trials crossing the box laid out in " +
                        std::to_string(attempts) + " draws");

  int successes = 0;
  const ProgressRate pace(context.progress);  // from the first goal: laying the trials out is quick
  for (const Goal& goal : goals) {
    // An ABSOLUTE move sweeps the straight joint path and would stop at the box: reposition without it.
    clearWorkspace(context);
    context.arm.move(goal.start, ArmPort::Mode::kAbsolute);
    context.scene->setObstacles({box});
    successes += sendReachGoal(context, progress, goal.probe_set, goal.target_px, goals_config, pace).success ? 1 : 0;
  }
  clearWorkspace(context);
  context.progress.info("[avoidance] " + std::to_string(successes) + "/" + std::to_string(progress.total) +
                        " goals reached around the box (the demo and " + std::to_string(goals_config.trials) +
                        " trials)");
  progress.phase_done = true;
  context.progress.report(progress);
}

}  // namespace experiment
}  // namespace visual_collision_learning

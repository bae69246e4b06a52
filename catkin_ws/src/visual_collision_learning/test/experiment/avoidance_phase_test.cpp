// The avoidance phase against a fake arm, scene and planner; its layout checked against our own ground truth
// (sim::ArmKinematics and sim::CollisionWorld over the default scene), not the phase's.
#include "fake_ports.h"

#include "visual_collision_learning/common/config_error.h"
#include "visual_collision_learning/experiment/obstacle_layout.h"
#include "visual_collision_learning/experiment/phases/avoidance_phase.h"
#include "visual_collision_learning/jacobian/test_displacements.h"
#include "visual_collision_learning/sim/arm_kinematics.h"
#include "visual_collision_learning/sim/collision_world.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>

namespace ex = visual_collision_learning::experiment;
namespace jac = visual_collision_learning::jacobian;
namespace sim = visual_collision_learning::sim;
using ex::testing::FakeArm;
using ex::testing::FakeReach;
using ex::testing::FakeScene;
using ex::testing::paperLimits;
using ex::testing::PostureTrackingPerception;
using ex::testing::postureOf;
using ex::testing::RecordingProgress;
using visual_collision_learning::ConfigError;

namespace {

/// config/experiment.yaml's avoidance section.
ex::AvoidancePhase::Config avoidanceConfig(int trials) {
  ex::AvoidancePhase::Config c;
  c.goals.demo_start = Eigen::Vector2d(0.8, 0.35);
  c.goals.demo_target = Eigen::Vector2d(0.1, 0.85);
  c.goals.trials = trials;
  c.goals.margin = 0.1;
  c.goals.min_separation = 0.35;
  c.goals.max_steps = 0;
  c.goals.goal_timeout = 600.0;
  c.goals.body_timeout = 1.0;
  c.clearance = 0.01;
  c.path_clearance = 0.002;
  c.line_step = 0.01;
  c.min_crossing = 0.1;
  c.grid_step = 0.02;
  return c;
}

/// Records, for every command, how many obstacles stood in the scene when it was sent.
class SceneAwareArm : public FakeArm {
 public:
  SceneAwareArm(ex::JointLimits limits, const FakeScene& scene) : FakeArm(limits), scene_(scene) {}
  ex::ArmStep move(const Eigen::Vector2d& q, Mode mode) override {
    obstacles_at_move.push_back(scene_.calls.empty() ? 0 : scene_.calls.back().size());
    return FakeArm::move(q, mode);
  }
  std::vector<std::size_t> obstacles_at_move;

 private:
  const FakeScene& scene_;
};

struct Rig {
  explicit Rig(std::uint32_t seed = 5) : context{arm, perception, &scene, progress, seed, &reach} {}
  FakeScene scene;  // the default scene: the paper's arm, as config/scenes/default.yaml
  SceneAwareArm arm{paperLimits(), scene};
  PostureTrackingPerception perception{arm};
  RecordingProgress progress;
  FakeReach reach{arm, scene};
  ex::PhaseContext context;
};

/// Our own ground truth: the default scene's arm and the box the phase placed.
class Truth {
 public:
  explicit Truth(const ex::ObstaclePlacement& placement) : kinematics_(sim::SceneConfig().arm), world_(kinematics_) {
    sim::Box box;
    box.name = placement.name;
    box.pose = Eigen::Translation3d(placement.position) * Eigen::AngleAxisd(placement.yaw, Eigen::Vector3d::UnitZ());
    box.size = placement.size;
    world_.setObstacles({box});
  }
  double distance(const Eigen::Vector2d& q) { return world_.distances(q).at(0); }
  /// The deepest penetration along the straight joint path, sampled every 0.002 rad [m] (> 0: it hits the box).
  double deepestAlong(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const int n = static_cast<int>(std::ceil((b - a).norm() / 0.002));
    double deepest = -1.0;
    for (int k = 0; k <= n; ++k) deepest = std::max(deepest, -distance(a + (b - a) * (k / double(n))));
    return deepest;
  }
  /// The fraction of the straight joint path inside the box, sampled every 0.002 rad.
  double fractionInside(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const int n = static_cast<int>(std::ceil((b - a).norm() / 0.002));
    int inside = 0;
    for (int k = 0; k <= n; ++k) inside += distance(a + (b - a) * (k / double(n))) < 0;
    return inside / (n + 1.0);
  }
  /// A breadth-first search from a to b over a 0.01 rad joint grid, cells free when clear of the box.
  bool wayAround(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const ex::JointLimits l = paperLimits();
    const double step = 0.01;
    const int n1 = static_cast<int>((l.q_max[0] - l.q_min[0]) / step) + 1;
    const int n2 = static_cast<int>((l.q_max[1] - l.q_min[1]) / step) + 1;
    auto cell = [&](const Eigen::Vector2d& q) {
      return static_cast<int>(std::lround((q[0] - l.q_min[0]) / step)) +
             n1 * static_cast<int>(std::lround((q[1] - l.q_min[1]) / step));
    };
    std::vector<bool> seen(static_cast<std::size_t>(n1 * n2));
    std::deque<int> queue{cell(a)};
    seen[static_cast<std::size_t>(cell(a))] = true;
    while (!queue.empty()) {
      const int c = queue.front();
      queue.pop_front();
      if (c == cell(b)) return true;
      const int i = c % n1, j = c / n1;
      const std::pair<int, int> neighbours[4] = {{i + 1, j}, {i - 1, j}, {i, j + 1}, {i, j - 1}};
      for (const auto& [ni, nj] : neighbours) {
        if (ni < 0 || nj < 0 || ni >= n1 || nj >= n2 || seen[static_cast<std::size_t>(ni + n1 * nj)]) continue;
        seen[static_cast<std::size_t>(ni + n1 * nj)] = true;
        if (distance(l.q_min + step * Eigen::Vector2d(ni * 1.0, nj * 1.0)) > 0) queue.push_back(ni + n1 * nj);
      }
    }
    return false;
  }

 private:
  sim::ArmKinematics kinematics_;
  sim::CollisionWorld world_;
};

ex::ObstaclePlacement placeB() {
  return ex::boxBesideLink2(sim::SceneConfig(), ex::postureAtFraction(paperLimits(), Eigen::Vector2d(0.85, 0.45)), 0.7,
                            0.005, Eigen::Vector3d(0.08, 0.08, 0.15), "box_avoidance");
}

}  // namespace

TEST(AvoidancePhase, TheDefaultDemoRunsThroughTheBoxAtPlaceBAndAWayLeadsRoundIt) {
  Truth truth(placeB());
  const Eigen::Vector2d start(jac::degToRad(40), jac::degToRad(85));    // fractions (0.8, 0.35)
  const Eigen::Vector2d target(jac::degToRad(5), jac::degToRad(135));   // fractions (0.1, 0.85)
  EXPECT_GT(truth.distance(start), 0.03);
  EXPECT_GT(truth.distance(target), 0.03);
  EXPECT_GT(truth.fractionInside(start, target), 0.2);  // through it, not a graze
  EXPECT_TRUE(truth.wayAround(start, target));
}

TEST(AvoidancePhase, EveryTrialsStraightPathCrossesTheBoxFromAndToPosturesClearOfIt) {
  Rig rig;
  ex::AvoidancePhase(avoidanceConfig(30)).run(rig.context);
  const ex::ObstaclePlacement box = placeB();
  Truth truth(box);
  ASSERT_EQ(rig.reach.goals.size(), 31u);
  const ex::JointLimits l = paperLimits();
  const Eigen::Vector2d inset = 0.1 * (l.q_max - l.q_min);
  for (std::size_t k = 0; k < rig.reach.goals.size(); ++k) {
    const FakeReach::Goal& g = rig.reach.goals[k];
    // The box at place B stands for every goal.
    ASSERT_EQ(g.obstacles.size(), 1u) << "goal " << k;
    EXPECT_EQ(g.obstacles[0].name, "box_avoidance");
    EXPECT_TRUE(g.obstacles[0].position.isApprox(box.position, 1e-12)) << "goal " << k;
    EXPECT_NEAR(g.obstacles[0].yaw, box.yaw, 1e-12);
    EXPECT_EQ(g.obstacles[0].size, box.size);
    EXPECT_EQ(g.max_steps, 0u);
    const Eigen::Vector2d target = postureOf(g.target_px);
    EXPECT_GE(truth.distance(g.q), 0.01) << "goal " << k;
    EXPECT_GE(truth.distance(target), 0.01) << "goal " << k;
    EXPECT_GT(truth.deepestAlong(g.q, target), 0.0) << "goal " << k;
    // min_crossing, within the phase's sampling (0.01 rad) at either end of the stretch inside
    EXPECT_GE(truth.fractionInside(g.q, target) * (target - g.q).norm(), 0.1 - 0.02) << "goal " << k;
    if (k == 0) continue;
    EXPECT_GE((target - g.q).norm(), 0.35) << "trial " << k;
    for (const Eigen::Vector2d& q : {target, g.q}) {
      EXPECT_GE((q - l.q_min - inset).minCoeff(), 0.0) << "trial " << k;
      EXPECT_GE((l.q_max - inset - q).minCoeff(), 0.0) << "trial " << k;
    }
  }
  // The demo: reaching's postures.
  EXPECT_TRUE(rig.reach.goals[0].q.isApprox(Eigen::Vector2d(jac::degToRad(40), jac::degToRad(85)), 1e-12));
  EXPECT_TRUE(postureOf(rig.reach.goals[0].target_px)
                  .isApprox(Eigen::Vector2d(jac::degToRad(5), jac::degToRad(135)), 1e-12));
  // All 31 targets observed first, then a start per goal; the box never stood while the driver moved the arm.
  ASSERT_EQ(rig.arm.sent.size(), 31u + 31);
  for (std::size_t k = 0; k < 31; ++k) {
    EXPECT_TRUE(rig.arm.sent[k].q.isApprox(postureOf(rig.reach.goals[k].target_px), 1e-12)) << "goal " << k;
    EXPECT_EQ(rig.arm.sent[31 + k].q, rig.reach.goals[k].q) << "goal " << k;
  }
  for (std::size_t k = 0; k < rig.arm.obstacles_at_move.size(); ++k) {
    EXPECT_EQ(rig.arm.obstacles_at_move[k], 0u) << "command " << k;
  }
  ASSERT_FALSE(rig.scene.calls.empty());
  EXPECT_TRUE(rig.scene.calls.back().empty());  // clear at the end
  // Progress as reaching's.
  const auto& reports = rig.progress.reports;
  ASSERT_EQ(reports.size(), 1u + 31 + 1);
  EXPECT_EQ(reports[1].probe_set, "avoidance");
  EXPECT_EQ(reports[2].probe_set, "avoidance");
  EXPECT_EQ(reports[31].index, 31u);
  EXPECT_EQ(reports[31].total, 31u);
  EXPECT_EQ(reports[31].probe_id, 0u);
  EXPECT_TRUE(reports.back().phase_done);
  EXPECT_EQ(reports.back().phase, "avoidance");
  const auto& lines = rig.progress.lines;
  EXPECT_NE(std::find(lines.begin(), lines.end(), "avoidance 1/31: success in 3 steps (shortest 2)"), lines.end());
  EXPECT_TRUE(rig.progress.warnings.empty());
}

TEST(AvoidancePhase, TrialsFollowTheSeed) {
  Rig a(5), b(5), c(6);
  for (Rig* r : {&a, &b, &c}) ex::AvoidancePhase(avoidanceConfig(5)).run(r->context);
  ASSERT_EQ(a.arm.sent.size(), 12u);
  ASSERT_EQ(c.arm.sent.size(), 12u);
  int differ = 0;
  for (std::size_t k = 0; k < a.arm.sent.size(); ++k) {
    EXPECT_EQ(a.arm.sent[k].q, b.arm.sent[k].q) << "command " << k;
    differ += a.arm.sent[k].q != c.arm.sent[k].q;
  }
  EXPECT_EQ(differ, 10);  // all but the demo's target and start
}

TEST(AvoidancePhase, AFailedGoalDoesNotAbortThePhase) {
  Rig rig;
  ex::ReachOutcome stuck;
  stuck.steps = 200;
  stuck.blocked = 12;
  stuck.reason = "max_steps reached";
  rig.reach.outcomes = {stuck, stuck};
  ex::AvoidancePhase(avoidanceConfig(3)).run(rig.context);
  EXPECT_EQ(rig.reach.goals.size(), 4u);
  EXPECT_EQ(rig.progress.lines[2], "avoidance 1/4: failed after 200 steps (shortest 0), 12 blocked: max_steps reached");
  EXPECT_TRUE(rig.scene.calls.back().empty());
  EXPECT_TRUE(rig.progress.reports.back().phase_done);
}

TEST(AvoidancePhase, AMissingBodyAtATrialsTargetIsDrawnAgain) {
  Rig rig;
  rig.perception.missing = {2};  // the first trial's target posture, after the demo's
  ex::AvoidancePhase(avoidanceConfig(3)).run(rig.context);
  ASSERT_EQ(rig.progress.warnings.size(), 1u);
  EXPECT_NE(rig.progress.warnings[0].find("no tracked body"), std::string::npos) << rig.progress.warnings[0];
  ASSERT_EQ(rig.reach.goals.size(), 4u);
  EXPECT_TRUE(postureOf(rig.reach.goals[1].target_px).isApprox(rig.arm.sent[2].q, 1e-12));
  EXPECT_EQ(rig.arm.sent.size(), 1u + 1 + 3 + 4);
}

TEST(AvoidancePhase, WithoutAPlannerOrASceneItStopsBeforeAnyCommand) {
  Rig no_planner;
  no_planner.context.reach = nullptr;
  EXPECT_THROW(ex::AvoidancePhase(avoidanceConfig(2)).run(no_planner.context), ex::PortError);
  EXPECT_TRUE(no_planner.arm.sent.empty());
  Rig no_scene;
  no_scene.context.scene = nullptr;
  try {
    ex::AvoidancePhase(avoidanceConfig(2)).run(no_scene.context);
    FAIL() << "no exception";
  } catch (const ex::PortError& e) {
    EXPECT_NE(std::string(e.what()).find("scene port"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("a person"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(no_scene.arm.sent.empty());
}

TEST(AvoidancePhase, ADemoPostureInTheBoxOrAPlaceWithoutCrossingTrialsIsAConfigError) {
  Rig in_box;
  ex::AvoidancePhase::Config c = avoidanceConfig(2);
  c.goals.demo_start = Eigen::Vector2d(0.9, 0.6);  // (45, 110) deg: link 2 inside the box at place B
  try {
    ex::AvoidancePhase(c).run(in_box.context);
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.parameter(), "avoidance/demo_start");
  }
  EXPECT_TRUE(in_box.arm.sent.empty());

  // Trial postures confined to +-2.5 deg and +-5 deg around (25, 100) deg, well clear of the box: none crosses it.
  Rig confined;
  c = avoidanceConfig(2);
  c.goals.margin = 0.45;
  c.goals.min_separation = 0.05;
  try {
    ex::AvoidancePhase(c).run(confined.context);
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.parameter(), "scene/test_box/place_b");
    EXPECT_NE(std::string(e.what()).find("leaves no crossing trials"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(confined.reach.goals.empty());
}

namespace {

std::map<std::string, std::vector<double>> avoidanceKeys() {
  return {{"demo_start", {0.8, 0.35}},
          {"demo_target", {0.1, 0.85}},
          {"trials", {30}},
          {"margin", {0.1}},
          {"min_separation", {0.35}},
          {"max_steps", {0}},
          {"goal_timeout", {600}},
          {"body_timeout", {10}},
          {"clearance", {0.01}},
          {"path_clearance", {0.002}},
          {"line_step", {0.01}},
          {"min_crossing", {0.1}},
          {"grid_step", {0.02}}};
}

}  // namespace

TEST(AvoidancePhase, TheFactoryReadsEveryKeyAndNamesAMissingOrBadOne) {
  ex::MapConfigSource good("/d/avoidance", avoidanceKeys());
  EXPECT_NE(ex::makeAvoidancePhase(good), nullptr);
  for (const auto& [key, value] : avoidanceKeys()) {
    auto keys = avoidanceKeys();
    keys.erase(key);
    ex::MapConfigSource missing("/d/avoidance", keys);
    try {
      ex::makeAvoidancePhase(missing);
      ADD_FAILURE() << "no exception without " << key;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.parameter(), "/d/avoidance/" + key);
    }
  }
  const std::vector<std::pair<std::string, std::vector<double>>> bad = {
      {"trials", {-3}},        {"clearance", {-0.01}}, {"path_clearance", {0.02}},
      {"line_step", {0}},      {"grid_step", {0.5}},          {"margin", {-0.1}},     {"min_crossing", {0}}};
  for (const auto& [key, value] : bad) {
    ex::MapConfigSource c("/d/avoidance", avoidanceKeys());
    c.set(key, value);
    try {
      ex::makeAvoidancePhase(c);
      ADD_FAILURE() << "no exception for " << key;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.parameter(), "/d/avoidance/" + key);
    }
  }
}

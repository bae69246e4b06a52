// The reaching phase against a fake arm and a fake planner: the goals it sends, in which order, how it fails.
#include "fake_ports.h"

#include "visual_collision_learning/common/config_error.h"
#include "visual_collision_learning/experiment/obstacle_layout.h"
#include "visual_collision_learning/experiment/phases/reaching_phase.h"
#include "visual_collision_learning/jacobian/test_displacements.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

namespace ex = visual_collision_learning::experiment;
namespace jac = visual_collision_learning::jacobian;
using ex::testing::FakeArm;
using ex::testing::FakeReach;
using ex::testing::FakeScene;
using ex::testing::paperLimits;
using ex::testing::PostureTrackingPerception;
using ex::testing::postureOf;
using ex::testing::RecordingProgress;
using visual_collision_learning::ConfigError;

namespace {

ex::ReachingPhase::Config reachingConfig(int trials) {
  ex::ReachingPhase::Config c;
  c.demo_start = Eigen::Vector2d(0.8, 0.35);
  c.demo_target = Eigen::Vector2d(0.1, 0.85);
  c.trials = trials;
  c.margin = 0.1;
  c.min_separation = 0.35;
  c.max_steps = 50;
  c.goal_timeout = 60.0;
  c.body_timeout = 1.0;
  return c;
}

struct Rig {
  explicit Rig(std::uint32_t seed = 5) : context{arm, perception, &scene, progress, seed, &reach} {}
  FakeArm arm{paperLimits()};
  PostureTrackingPerception perception{arm};
  FakeScene scene;
  RecordingProgress progress;
  FakeReach reach{arm, scene};
  ex::PhaseContext context;
};

ex::ReachOutcome failure(std::uint32_t steps, const std::string& reason) {
  ex::ReachOutcome o;
  o.steps = steps;
  o.shortest_steps = 9;
  o.reason = reason;
  return o;
}

}  // namespace

TEST(ReachingPhase, TheDemoComesFirstFromItsStartToTheBodyAtItsTarget) {
  Rig rig;
  ex::ReachingPhase(reachingConfig(4)).run(rig.context);
  const ex::JointLimits l = paperLimits();
  const Eigen::Vector2d demo_target(jac::degToRad(5), jac::degToRad(135));  // fractions (0.1, 0.85)
  const Eigen::Vector2d demo_start(jac::degToRad(40), jac::degToRad(85));   // fractions (0.8, 0.35)
  ASSERT_EQ(rig.reach.goals.size(), 5u);
  // The demo: the target observed first, then the start, then the goal to the target's body.
  ASSERT_EQ(rig.arm.sent.size(), 10u);
  EXPECT_TRUE(rig.arm.sent[0].q.isApprox(demo_target, 1e-12));
  EXPECT_TRUE(rig.arm.sent[1].q.isApprox(demo_start, 1e-12));
  EXPECT_TRUE(rig.reach.goals[0].q.isApprox(demo_start, 1e-12));
  EXPECT_TRUE(postureOf(rig.reach.goals[0].target_px).isApprox(demo_target, 1e-12));
  // Every command is a repositioning: the planner does the moving.
  for (const auto& c : rig.arm.sent) EXPECT_EQ(c.mode, ex::ArmPort::Mode::kAbsolute);
  for (std::size_t k = 0; k < rig.reach.goals.size(); ++k) {
    const FakeReach::Goal& g = rig.reach.goals[k];
    EXPECT_EQ(g.max_steps, 50u);
    EXPECT_EQ(g.timeout_s, 60.0);
    EXPECT_TRUE(g.obstacles.empty());
    if (k == 0) continue;
    const Eigen::Vector2d target = postureOf(g.target_px);
    EXPECT_TRUE(rig.arm.sent[2 * k].q.isApprox(target, 1e-12)) << "trial " << k;
    EXPECT_EQ(rig.arm.sent[2 * k + 1].q, g.q) << "trial " << k;
    EXPECT_GE((target - g.q).norm(), 0.35) << "trial " << k;
    const Eigen::Vector2d inset = 0.1 * (l.q_max - l.q_min);
    for (const Eigen::Vector2d& q : {target, g.q}) {
      EXPECT_GE((q - l.q_min - inset).minCoeff(), 0.0) << "trial " << k;
      EXPECT_GE((l.q_max - inset - q).minCoeff(), 0.0) << "trial " << k;
    }
  }
  // Progress: the start, one report per goal (no probe: the evaluator scores the action's results), done.
  const auto& reports = rig.progress.reports;
  ASSERT_EQ(reports.size(), 1u + 5 + 1);
  for (std::size_t k = 0; k < reports.size(); ++k) {
    EXPECT_EQ(reports[k].phase, "reaching");
    EXPECT_EQ(reports[k].total, 5u);
    EXPECT_EQ(reports[k].probe_id, 0u);
    EXPECT_EQ(reports[k].index, std::min<std::uint32_t>(k, 5));
    EXPECT_EQ(reports[k].phase_done, k == 6);
  }
  EXPECT_EQ(reports[1].probe_set, "reaching");
  EXPECT_EQ(reports[2].probe_set, "reaching");
  EXPECT_EQ(reports[5].probe_set, "reaching");
  ASSERT_GE(rig.progress.lines.size(), 5u);
  EXPECT_EQ(rig.progress.lines[0], "reaching 1/5: success in 3 steps (shortest 2)");
  EXPECT_EQ(rig.progress.lines[4], "reaching 5/5: success in 3 steps (shortest 2)");
  ASSERT_EQ(rig.scene.calls.size(), 1u);  // the workspace is cleared first
  EXPECT_TRUE(rig.scene.calls[0].empty());
  EXPECT_TRUE(rig.progress.warnings.empty());
}

TEST(ReachingPhase, TrialsFollowTheSeed) {
  Rig a(5), b(5), c(6);
  for (Rig* r : {&a, &b, &c}) ex::ReachingPhase(reachingConfig(6)).run(r->context);
  ASSERT_EQ(a.arm.sent.size(), 14u);
  ASSERT_EQ(c.arm.sent.size(), 14u);
  int differ = 0;
  for (std::size_t k = 0; k < a.arm.sent.size(); ++k) {
    EXPECT_EQ(a.arm.sent[k].q, b.arm.sent[k].q) << "command " << k;
    differ += a.arm.sent[k].q != c.arm.sent[k].q;
  }
  EXPECT_EQ(a.arm.sent[0].q, c.arm.sent[0].q);  // the demo is no draw
  EXPECT_EQ(a.arm.sent[1].q, c.arm.sent[1].q);
  EXPECT_EQ(differ, 12);
}

TEST(ReachingPhase, AFailedGoalIsAnOutcomeAndTheTrialsGoOn) {
  Rig rig;
  rig.reach.outcomes = {failure(200, "max_steps reached"), ex::ReachOutcome{}, failure(7, "")};
  rig.reach.outcomes[1].success = true;
  rig.reach.outcomes[1].steps = 14;
  rig.reach.outcomes[1].shortest_steps = 12;
  rig.reach.outcomes[1].blocked = 2;
  ex::ReachingPhase(reachingConfig(4)).run(rig.context);
  EXPECT_EQ(rig.reach.goals.size(), 5u);
  ASSERT_EQ(rig.progress.lines.size(), 6u);
  EXPECT_EQ(rig.progress.lines[0], "reaching 1/5: failed after 200 steps (shortest 9): max_steps reached");
  EXPECT_EQ(rig.progress.lines[1], "reaching 2/5: success in 14 steps (shortest 12), 2 blocked");
  EXPECT_EQ(rig.progress.lines[2], "reaching 3/5: failed after 7 steps (shortest 9): no reason given");
  EXPECT_NE(rig.progress.lines[5].find("3/5 goals reached"), std::string::npos) << rig.progress.lines[5];
  EXPECT_TRUE(rig.progress.reports.back().phase_done);
}

TEST(ReachingPhase, WithoutAPlannerItStopsBeforeAnyCommand) {
  Rig rig;
  rig.context.reach = nullptr;
  try {
    ex::ReachingPhase(reachingConfig(2)).run(rig.context);
    FAIL() << "no exception";
  } catch (const ex::PortError& e) {
    EXPECT_STREQ(e.what(), "reaching needs the planner's reach action (GridPlanner)");
  }
  EXPECT_TRUE(rig.arm.sent.empty());
}

TEST(ReachingPhase, APlannerThatDoesNotAnswerEndsThePhase) {
  Rig rig;
  rig.reach.answering = false;
  EXPECT_THROW(ex::ReachingPhase(reachingConfig(2)).run(rig.context), ex::PortError);
  EXPECT_EQ(rig.arm.sent.size(), 2u);  // the demo's target and start, then the goal that nobody answered
  EXPECT_FALSE(rig.progress.reports.back().phase_done);
}

TEST(ReachingPhase, AMissingBodyAtATrialsTargetIsDrawnAgainButAtTheDemosItStops) {
  Rig rig;
  rig.perception.missing = {3};  // the first trial's target posture (after the demo's target and start)
  ex::ReachingPhase(reachingConfig(2)).run(rig.context);
  ASSERT_EQ(rig.progress.warnings.size(), 1u);
  EXPECT_NE(rig.progress.warnings[0].find("no tracked body"), std::string::npos) << rig.progress.warnings[0];
  ASSERT_EQ(rig.reach.goals.size(), 3u);
  ASSERT_EQ(rig.arm.sent.size(), 2u + 1 + 2 * 2);
  EXPECT_TRUE(postureOf(rig.reach.goals[1].target_px).isApprox(rig.arm.sent[3].q, 1e-12));  // drawn again
  EXPECT_NE(rig.arm.sent[2].q, rig.arm.sent[3].q);

  Rig demo;
  demo.perception.missing = {1};
  EXPECT_THROW(ex::ReachingPhase(reachingConfig(2)).run(demo.context), ex::PortError);
  EXPECT_TRUE(demo.reach.goals.empty());

  Rig silent;
  silent.perception.missing = {3, 4, 5, 6, 7};
  try {
    ex::ReachingPhase(reachingConfig(2)).run(silent.context);
    FAIL() << "no exception";
  } catch (const ex::PortError& e) {
    EXPECT_NE(std::string(e.what()).find("5 target postures in a row"), std::string::npos) << e.what();
  }
  EXPECT_EQ(silent.reach.goals.size(), 1u);  // the demo
}

TEST(ReachingPhase, ASeparationThatCannotFitInsideTheMarginsStopsBeforeAnyCommand) {
  Rig rig;
  ex::ReachingPhase::Config c = reachingConfig(2);
  c.min_separation = 1.6;  // the range inside 10 % margins: 40 x 80 deg, 1.56 rad corner to corner
  try {
    ex::ReachingPhase(c).run(rig.context);
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.parameter(), "min_separation");
  }
  EXPECT_TRUE(rig.arm.sent.empty());
  c.trials = 0;  // only the demo: nothing to separate
  ex::ReachingPhase(c).run(rig.context);
  EXPECT_EQ(rig.reach.goals.size(), 1u);
}

namespace {

std::map<std::string, std::vector<double>> reachingKeys() {
  return {{"demo_start", {0.8, 0.35}}, {"demo_target", {0.1, 0.85}}, {"trials", {30}},
          {"margin", {0.1}},           {"min_separation", {0.35}},    {"max_steps", {0}},
          {"goal_timeout", {600}},     {"body_timeout", {10}}};
}

}  // namespace

TEST(ReachingPhase, TheFactoryReadsEveryKeyAndNamesAMissingOrBadOne) {
  ex::MapConfigSource good("/d/reaching", reachingKeys());
  EXPECT_NE(ex::makeReachingPhase(good), nullptr);
  for (const auto& [key, value] : reachingKeys()) {
    auto keys = reachingKeys();
    keys.erase(key);
    ex::MapConfigSource missing("/d/reaching", keys);
    try {
      ex::makeReachingPhase(missing);
      ADD_FAILURE() << "no exception without " << key;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.parameter(), "/d/reaching/" + key);
    }
  }
  const std::vector<std::pair<std::string, std::vector<double>>> bad = {
      {"demo_start", {1.2, 0.3}}, {"demo_target", {0.5}},     {"trials", {-1}},     {"trials", {2.5}},
      {"margin", {0.5}},          {"min_separation", {-0.1}}, {"max_steps", {1.5}}, {"goal_timeout", {0}},
      {"body_timeout", {-1}}};
  for (const auto& [key, value] : bad) {
    ex::MapConfigSource c("/d/reaching", reachingKeys());
    c.set(key, value);
    try {
      ex::makeReachingPhase(c);
      ADD_FAILURE() << "no exception for " << key;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.parameter(), "/d/reaching/" + key);
    }
  }
}

TEST(ReachingPhase, ReachingAndAvoidanceFollowCollisionLearningInTheRegistry) {
  const auto& registry = ex::phaseRegistry();
  auto at = [&](const std::string& name) {
    return std::find_if(registry.begin(), registry.end(), [&](const ex::PhaseInfo& p) { return p.name == name; }) -
           registry.begin();
  };
  ASSERT_LT(at("collision_learning"), static_cast<long>(registry.size()));
  EXPECT_EQ(at("reaching"), at("collision_learning") + 1);
  EXPECT_EQ(at("avoidance"), at("collision_learning") + 2);
}

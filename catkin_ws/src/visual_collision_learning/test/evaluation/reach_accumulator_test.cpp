#include "visual_collision_learning/evaluation/reach_accumulator.h"

#include "visual_collision_learning/evaluation/run_evaluator.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace vcl = visual_collision_learning;
namespace ev = vcl::evaluation;

namespace {

ev::ReachGoalInput goal(const std::string& phase, bool success, std::uint32_t steps, std::uint32_t shortest,
                        std::uint32_t first, std::uint32_t last, const std::string& reason = "") {
  ev::ReachGoalInput g;
  g.phase = phase;
  g.target_px = Eigen::Vector2d(320, 240);
  g.success = success;
  g.steps = steps;
  g.shortest_steps = shortest;
  g.first_command = first;
  g.last_command = last;
  g.path = {Eigen::Vector2d(100, 200), Eigen::Vector2d(110.5, 200)};
  g.reason = reason;
  return g;
}

bool has(const std::string& dump, const std::string& part) { return dump.find(part) != std::string::npos; }

}  // namespace

// Reaching: a demo (12 steps over a shortest 10: ratio 1.2) and five trials — successes of 8/8, 15/10 and 5/0
// (shortest unknown: in mean_steps, not in the ratio), failures "max_steps" and "target outside the grid".
// success_rate 3/5, mean_steps (8 + 15 + 5) / 3, mean_path_ratio (1.0 + 1.5) / 2.
TEST(ReachAccumulator, TheDemoIsApartFromTheTrialsAndTheMeansAreOverTheSuccessfulOnes) {
  ev::ReachAccumulator acc;
  acc.addGoal(goal("reaching", true, 12, 10, 1, 12));
  acc.addGoal(goal("reaching", true, 8, 8, 13, 20));
  acc.addGoal(goal("reaching", true, 15, 10, 21, 35));
  acc.addGoal(goal("reaching", false, 200, 9, 36, 235, "max_steps"));
  acc.addGoal(goal("reaching", false, 0, 0, 0, 0, "target outside the grid"));
  acc.addGoal(goal("reaching", true, 5, 0, 236, 240));
  const std::string dump = acc.block("reaching").dump();
  EXPECT_EQ(dump.find("{\n  \"trials\": 5,\n  \"successes\": 3,\n  \"success_rate\": 0.6,\n  \"mean_steps\": 9.33333,\n"
                      "  \"mean_path_ratio\": 1.25,\n"
                      "  \"demo\": {\n    \"success\": true,\n    \"steps\": 12,\n    \"shortest_steps\": 10,\n"
                      "    \"path_ratio\": 1.2,\n    \"contacts\": 0,\n    \"blocked\": 0,\n"
                      "    \"reason\": \"\"\n  },\n"
                      "  \"failures\": {\n    \"max_steps\": 1,\n    \"target outside the grid\": 1\n  },\n"
                      "  \"goals\": [{\n      \"demo\": true,\n      \"target_px\": [320, 240],\n"
                      "      \"path_px\": [[100, 200], [110.5, 200]],\n      \"success\": true,\n"),
            0u)
      << dump;
  EXPECT_FALSE(has(dump, "\"contacts\": 0,\n  \"mean_contacts\""));  // contacts are avoidance's
  EXPECT_EQ(dump.find("\"demo\": true"), dump.rfind("\"demo\": true"));  // one demo
  EXPECT_TRUE(has(dump, "\"demo\": false,\n      \"target_px\": [320, 240],\n"
                        "      \"path_px\": [[100, 200], [110.5, 200]],\n"
                        "      \"success\": false,\n      \"steps\": 200,\n      \"shortest_steps\": 9,\n"
                        "      \"blocked\": 0,\n      \"contacts\": 0,\n      \"reason\": \"max_steps\"\n"))
      << dump;
  EXPECT_TRUE(acc.hasGoals("reaching"));
  EXPECT_FALSE(acc.hasGoals("avoidance"));
}

// Avoidance, commands 100..110 the demo's, 111..120 trial 1's, 121..130 trial 2's. Hits: 99 (before the demo),
// 100 and 110 (the demo's ends: inclusive), 105 (after the demo's result), 120 (trial 1's last, after its result),
// 126 (then reported not hit: the later report replaces). Demo 3 contacts; trials 1 and 0: 1 in all, 0.5 a trial.
TEST(ReachAccumulator, ContactsComeFromGroundTruthBeforeAndAfterTheResult) {
  ev::ReachAccumulator acc;
  acc.addStepTruth(99, true);
  acc.addStepTruth(100, true);
  acc.addStepTruth(101, false);
  acc.addGoal(goal("avoidance", true, 11, 10, 100, 110));
  acc.addStepTruth(105, true);
  acc.addStepTruth(110, true);
  ev::ReachGoalInput first = goal("avoidance", true, 10, 10, 111, 120);
  first.blocked = 2;
  acc.addGoal(first);
  acc.addStepTruth(120, true);
  acc.addStepTruth(126, true);
  acc.addGoal(goal("avoidance", false, 10, 12, 121, 130, "unreachable"));
  acc.addStepTruth(126, false);
  EXPECT_EQ(acc.contacts(goal("avoidance", true, 11, 10, 100, 110)), 3);
  EXPECT_EQ(acc.contacts(goal("avoidance", true, 0, 0, 0, 0)), 0);  // no commands
  const std::string dump = acc.block("avoidance").dump();
  EXPECT_EQ(dump.find("{\n  \"trials\": 2,\n  \"successes\": 1,\n  \"success_rate\": 0.5,\n  \"contacts\": 1,\n"
                      "  \"mean_contacts\": 0.5,\n  \"trials_without_contact\": 1,\n  \"mean_steps\": 10,\n"
                      "  \"mean_path_ratio\": 1,\n"
                      "  \"demo\": {\n    \"success\": true,\n    \"steps\": 11,\n    \"shortest_steps\": 10,\n"
                      "    \"path_ratio\": 1.1,\n    \"contacts\": 3,\n    \"blocked\": 0,\n"
                      "    \"reason\": \"\"\n  },\n"
                      "  \"failures\": {\n    \"unreachable\": 1\n  },\n"),
            0u)
      << dump;
  EXPECT_TRUE(has(dump, "\"blocked\": 2,\n      \"contacts\": 1,\n")) << dump;
}

TEST(ReachAccumulator, GoalsOfOtherPhasesAreNotScoredAndAnEmptyPhaseHasNoBlock) {
  ev::ReachAccumulator acc;
  acc.addGoal(goal("", true, 3, 3, 1, 3));
  acc.addGoal(goal("idle", true, 3, 3, 4, 6));
  acc.addGoal(goal("collision_test_a", true, 3, 3, 7, 9));
  EXPECT_FALSE(acc.hasGoals("reaching"));
  EXPECT_FALSE(acc.hasGoals("avoidance"));
  EXPECT_FALSE(acc.hasGoals("idle"));
  EXPECT_EQ(acc.block("reaching").dump(), "{}\n");
  EXPECT_EQ(acc.block("idle").dump(), "{}\n");
  // The user's goals came first; the phase's own first goal is still its demo.
  acc.addGoal(goal("reaching", false, 4, 3, 10, 13, "no body"));
  acc.addGoal(goal("reaching", true, 6, 3, 14, 19));
  const std::string dump = acc.block("reaching").dump();
  EXPECT_EQ(dump.find("{\n  \"trials\": 1,\n  \"successes\": 1,\n  \"success_rate\": 1,\n  \"mean_steps\": 6,\n"
                      "  \"mean_path_ratio\": 2,\n"
                      "  \"demo\": {\n    \"success\": false,\n    \"steps\": 4,\n    \"shortest_steps\": 3,\n"
                      "    \"path_ratio\": null,\n    \"contacts\": 0,\n    \"blocked\": 0,\n"
                      "    \"reason\": \"no body\"\n  },\n"
                      "  \"failures\": {},\n"),  // the demo's failure is not a trial's
            0u)
      << dump;
}

TEST(ReachAccumulator, ADemoAloneHasNoRatesAndFailuresAreGroupedByReason) {
  ev::ReachAccumulator acc;
  acc.addGoal(goal("avoidance", true, 10, 10, 1, 10));
  std::string dump = acc.block("avoidance").dump();
  EXPECT_EQ(dump.find("{\n  \"trials\": 0,\n  \"successes\": 0,\n  \"success_rate\": null,\n  \"contacts\": 0,\n"
                      "  \"mean_contacts\": null,\n  \"trials_without_contact\": 0,\n  \"mean_steps\": null,\n"
                      "  \"mean_path_ratio\": null,\n"),
            0u)
      << dump;
  acc.addGoal(goal("avoidance", false, 200, 10, 11, 210, "max_steps"));
  acc.addGoal(goal("avoidance", false, 1, 10, 211, 211, "arm: timeout"));
  acc.addGoal(goal("avoidance", false, 200, 10, 212, 411, "max_steps"));
  acc.addGoal(goal("avoidance", false, 0, 0, 0, 0));
  dump = acc.block("avoidance").dump();
  EXPECT_TRUE(has(dump, "\"success_rate\": 0,\n")) << dump;
  EXPECT_TRUE(has(dump, "\"mean_steps\": null,\n  \"mean_path_ratio\": null,\n")) << dump;  // no success
  EXPECT_TRUE(
      has(dump, "\"failures\": {\n    \"arm: timeout\": 1,\n    \"max_steps\": 2,\n    \"unspecified\": 1\n  },\n"))
      << dump;
}

TEST(ReachAccumulator, HitsBeyondTheCapacityStayCountedForTheGoalsThatHoldThem) {
  ev::ReachAccumulator acc;
  acc.addGoal(goal("avoidance", true, 2, 2, 1, 2));
  for (std::uint32_t id = 1; id <= ev::ReachAccumulator::kHitCapacity + 2; ++id) acc.addStepTruth(id, true);
  // Hits 1 and 2 left the set; the demo, there already, keeps them.
  EXPECT_EQ(acc.contacts(goal("avoidance", true, 2, 2, 1, 2)), 0);
  EXPECT_TRUE(has(acc.block("avoidance").dump(), "\"path_ratio\": 1,\n    \"contacts\": 2,\n"));
}

TEST(ReachAccumulator, RunEvaluatorForwardsTheGroundTruthOfEachCommand) {
  ev::EvaluationConfig c;
  const vcl::sim::SceneConfig scene;
  c.setScene(scene);
  ev::RunEvaluator evaluator(c);
  ev::FrameTruth truth;
  truth.id = 7;
  truth.hit_obstacle = true;
  evaluator.addTruth(1000, truth);
  truth.id = 8;
  truth.hit_obstacle = false;
  evaluator.addTruth(2000, truth);
  EXPECT_EQ(evaluator.metrics().reach().contacts(goal("avoidance", true, 3, 3, 6, 8)), 1);
}

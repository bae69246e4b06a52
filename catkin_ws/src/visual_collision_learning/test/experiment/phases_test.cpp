// The phases against a fake arm: the commands they send, what they label as probes, how they fail.
#include "fake_ports.h"

#include "visual_collision_learning/common/config_error.h"
#include "visual_collision_learning/experiment/body_acquisition_plan.h"
#include "visual_collision_learning/experiment/obstacle_layout.h"
#include "visual_collision_learning/experiment/phases/body_acquisition_phase.h"
#include "visual_collision_learning/experiment/phases/collision_learning_phase.h"
#include "visual_collision_learning/experiment/phases/jacobian_learning_phase.h"
#include "visual_collision_learning/jacobian/test_displacements.h"

#include <gtest/gtest.h>

#include <map>

namespace ex = visual_collision_learning::experiment;
namespace jac = visual_collision_learning::jacobian;
using ex::testing::FakeArm;
using ex::testing::FakePerception;
using ex::testing::FakeScene;
using ex::testing::paperLimits;
using ex::testing::RecordingProgress;
using visual_collision_learning::ConfigError;

namespace {

struct Rig {
  FakeArm arm{paperLimits()};
  FakePerception perception;
  FakeScene scene;
  RecordingProgress progress;
  ex::PhaseContext context{arm, perception, &scene, progress, 5};
};

std::map<std::string, int> probesBySet(const std::vector<ex::Progress>& reports) {
  std::map<std::string, int> n;
  for (const ex::Progress& p : reports) {
    if (p.probe_id != 0) ++n[p.probe_set];
  }
  return n;
}

}  // namespace

TEST(BodyAcquisitionPhase, SendsThePlansPosturesAndProbesAndLabelsEachProbe) {
  Rig rig;
  ex::BodyAcquisitionPhase phase({3, 0.03, 0.05, 1.0});
  phase.run(rig.context);
  ex::BodyAcquisitionParams params;
  params.poses = 3;
  params.min_step = 0.03;
  params.max_step = 0.05;
  params.seed = 5;  // the context's seed
  params.q_min = {0.0, jac::degToRad(50)};
  params.q_max = {jac::degToRad(50), jac::degToRad(150)};
  const std::vector<ex::BodyProbe> plan = ex::makeBodyAcquisitionPlan(params);
  ASSERT_EQ(rig.arm.sent.size(), 6u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(rig.arm.sent[2 * k].mode, ex::ArmPort::Mode::kAbsolute);
    EXPECT_EQ(rig.arm.sent[2 * k].q, plan[k].posture);
    EXPECT_EQ(rig.arm.sent[2 * k + 1].mode, ex::ArmPort::Mode::kRelative);
    EXPECT_EQ(rig.arm.sent[2 * k + 1].q, plan[k].displacement);
  }
  // Bodies are asked for the probes (ids 2, 4, 6) only; the repositioning moves are not probes.
  EXPECT_EQ(rig.perception.asked, (std::vector<std::uint32_t>{2, 4, 6}));
  ASSERT_EQ(rig.progress.reports.size(), 5u);  // start, three probes, done
  EXPECT_EQ(rig.progress.reports[0].index, 0u);
  EXPECT_EQ(rig.progress.reports[3].probe_id, 6u);
  EXPECT_EQ(rig.progress.reports[3].index, 3u);
  EXPECT_EQ(rig.progress.reports[3].total, 3u);
  EXPECT_TRUE(rig.progress.reports[4].phase_done);
  EXPECT_EQ(rig.progress.reports[4].probe_id, 0u);
  EXPECT_EQ(probesBySet(rig.progress.reports), (std::map<std::string, int>{{"body_acquisition", 3}}));
  ASSERT_EQ(rig.scene.calls.size(), 1u);  // the workspace is cleared first
  EXPECT_TRUE(rig.scene.calls[0].empty());
  EXPECT_TRUE(rig.progress.warnings.empty());
}

TEST(BodyAcquisitionPhase, AMissingBodyIsWarnedAboutAndTheRunGoesOn) {
  Rig rig;
  rig.perception.missing = {4};
  ex::BodyAcquisitionPhase({3, 0.03, 0.05, 1.0}).run(rig.context);
  ASSERT_EQ(rig.progress.warnings.size(), 2u);  // the probe, then the phase's summary
  EXPECT_NE(rig.progress.warnings[0].find("command 4"), std::string::npos);
  EXPECT_NE(rig.progress.warnings[0].find("(body)"), std::string::npos) << rig.progress.warnings[0];
  EXPECT_NE(rig.progress.warnings[1].find("1 of 3 probes"), std::string::npos) << rig.progress.warnings[1];
  EXPECT_EQ(rig.arm.sent.size(), 6u);
  EXPECT_TRUE(rig.progress.reports.back().phase_done);
}

TEST(BodyAcquisitionPhase, ASilentDetectorStopsThePhaseNamingTheTopic) {
  Rig rig;
  for (std::uint32_t id = 2; id <= 40; id += 2) rig.perception.missing.push_back(id);  // every probe
  try {
    ex::BodyAcquisitionPhase({20, 0.03, 0.05, 1.0}).run(rig.context);
    FAIL() << "no exception";
  } catch (const ex::PortError& e) {
    EXPECT_NE(std::string(e.what()).find("body observation (body)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("body detector"), std::string::npos) << e.what();
  }
  EXPECT_EQ(rig.arm.sent.size(), 2u * ex::BodyAcquisitionPhase::kMaxMissingBodies);
  EXPECT_FALSE(rig.progress.reports.back().phase_done);
}

TEST(BodyAcquisitionPhase, OnARealArmWithoutSceneItAsksForAClearWorkspace) {
  Rig rig;
  ex::PhaseContext no_scene{rig.arm, rig.perception, nullptr, rig.progress, 5};
  ex::BodyAcquisitionPhase({1, 0.03, 0.05, 1.0}).run(no_scene);
  ASSERT_EQ(rig.progress.warnings.size(), 1u);
  EXPECT_NE(rig.progress.warnings[0].find("clear"), std::string::npos);
}

TEST(BodyAcquisitionPhase, ProbesLargerThanTheArmsRangeAreAConfigError) {
  Rig rig;
  ex::JointLimits tiny;
  tiny.q_min = Eigen::Vector2d(0, 0);
  tiny.q_max = Eigen::Vector2d(0.05, 0.05);
  FakeArm arm(tiny);
  ex::PhaseContext context{arm, rig.perception, &rig.scene, rig.progress, 1};
  EXPECT_THROW(ex::BodyAcquisitionPhase({3, 0.03, 0.05, 1.0}).run(context), ConfigError);
  EXPECT_TRUE(arm.sent.empty());
}

namespace {

ex::JacobianLearningPhase::Config jacobianConfig(int held_out, int sequence) {
  ex::JacobianLearningPhase::Config c;
  c.dq = Eigen::Vector2d(jac::degToRad(5), jac::degToRad(10));
  c.held_out = held_out;
  c.sequence = sequence;
  c.min_step = 0.03;
  c.max_step = 0.05;
  c.body_timeout = 1.0;
  c.grid_timeout = 1.0;
  return c;
}

}  // namespace

TEST(JacobianLearningPhase, VisitsTheAnnouncedGridsNodesWithTheJacobianModulesTests) {
  Rig rig;
  rig.perception.grid.n1 = 3;
  rig.perception.grid.n2 = 3;  // over the paper's range: nodes every 25 and 50 deg
  ex::JacobianLearningPhase::Config config = jacobianConfig(2, 3);
  config.chained = false;  // the paper's procedure as written
  ex::JacobianLearningPhase(config).run(rig.context);
  // 9 nodes x 4 tests x (go to the node, test) + 2 held-out x 2 + the sequence's start + 3 chained.
  ASSERT_EQ(rig.arm.sent.size(), 9u * 8 + 4 + 1 + 3);
  std::size_t k = 0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const auto tests = jac::nodeTestDisplacements(rig.perception.grid, i, j, jac::degToRad(5), jac::degToRad(10));
      for (const Eigen::Vector2d& dq : tests) {
        EXPECT_EQ(rig.arm.sent[k].mode, ex::ArmPort::Mode::kAbsolute);
        EXPECT_TRUE(rig.arm.sent[k].q.isApprox(rig.perception.grid.nodePosture(i, j), 1e-12));
        EXPECT_EQ(rig.arm.sent[k + 1].mode, ex::ArmPort::Mode::kRelative);
        EXPECT_EQ(rig.arm.sent[k + 1].q, dq);
        k += 2;
      }
    }
  }
  EXPECT_EQ(probesBySet(rig.progress.reports),
            (std::map<std::string, int>{{"jacobian_learning", 36}, {"jacobian_prediction", 2}, {"jacobian_sequence", 3}}));
  EXPECT_TRUE(rig.progress.reports.back().phase_done);
  EXPECT_EQ(rig.progress.reports.back().total, 36u + 2 + 3);
}

TEST(JacobianLearningPhase, TheSequenceIsChainedAndStaysWithinTheJointLimits) {
  Rig rig;
  rig.perception.grid.n1 = 2;
  rig.perception.grid.n2 = 2;
  ex::JacobianLearningPhase(jacobianConfig(0, 200)).run(rig.context);
  const std::size_t first = 4u * 8;  // after the sweep: the sequence's start posture
  ASSERT_EQ(rig.arm.sent.size(), first + 1 + 200);
  EXPECT_EQ(rig.arm.sent[first].mode, ex::ArmPort::Mode::kAbsolute);
  const ex::JointLimits l = paperLimits();
  for (std::size_t s = first + 1; s < rig.arm.steps.size(); ++s) {
    const ex::ArmStep& step = rig.arm.steps[s];
    EXPECT_EQ(rig.arm.sent[s].mode, ex::ArmPort::Mode::kRelative);
    EXPECT_EQ(step.q_before, rig.arm.steps[s - 1].q_after);  // chained: no return to a posture
    const double length = rig.arm.sent[s].q.norm();
    EXPECT_GE(length, 0.03 - 1e-12);
    EXPECT_LE(length, 0.05 + 1e-12);
    EXPECT_TRUE((step.q_after - l.q_min).minCoeff() >= 0 && (l.q_max - step.q_after).minCoeff() >= 0)
        << "left the joint range at command " << s;
  }
}

TEST(JacobianLearningPhase, AGridBeyondTheArmsLimitsOrNoGridStopsThePhaseBeforeAnyCommand) {
  Rig rig;
  rig.perception.grid.q_max[0] = jac::degToRad(60);  // the arm stops at 50 deg
  EXPECT_THROW(ex::JacobianLearningPhase(jacobianConfig(0, 0)).run(rig.context), ConfigError);
  EXPECT_TRUE(rig.arm.sent.empty());
  Rig none;
  none.perception.has_grid = false;
  EXPECT_THROW(ex::JacobianLearningPhase(jacobianConfig(0, 0)).run(none.context), ex::PortError);
  EXPECT_TRUE(none.arm.sent.empty());
}

TEST(JacobianLearningPhase, ALostBodyIsWarnedAboutButASilentTrackerStopsThePhase) {
  Rig rig;
  rig.perception.grid.n1 = 2;
  rig.perception.grid.n2 = 2;
  rig.perception.missing = {2, 6};  // two probes apart: warned, the sweep goes on
  ex::JacobianLearningPhase(jacobianConfig(0, 0)).run(rig.context);
  EXPECT_EQ(rig.progress.warnings.size(), 3u);  // two probes, then the phase's summary
  EXPECT_NE(rig.progress.warnings.back().find("2 of 16 probes"), std::string::npos) << rig.progress.warnings.back();
  EXPECT_EQ(rig.arm.sent.size(), 4u * 8);
  Rig silent;
  silent.perception.grid = rig.perception.grid;
  for (std::uint32_t id = 2; id <= 40; id += 2) silent.perception.missing.push_back(id);  // every probe
  try {
    ex::JacobianLearningPhase(jacobianConfig(0, 0)).run(silent.context);
    FAIL() << "no exception";
  } catch (const ex::PortError& e) {
    EXPECT_NE(std::string(e.what()).find("body tracker"), std::string::npos) << e.what();
  }
  EXPECT_EQ(silent.arm.sent.size(), 2u * ex::JacobianLearningPhase::kMaxMissingBodies);
}

TEST(JacobianLearningPhase, TheFactoryNamesABadValue) {
  ex::MapConfigSource c("/d/jacobian_learning", {{"dq", {0.1, 0.6}}, {"held_out", {1}}, {"sequence", {1}},
                                                 {"held_out_step", {0.03, 0.05}}, {"body_timeout", {1}},
                                                 {"grid_timeout", {1}}, {"chained", {1}}});
  try {
    ex::makeJacobianLearningPhase(c);
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.parameter(), "/d/jacobian_learning/dq");
  }
  c.set("dq", {0.1, 0.2});
  EXPECT_NE(ex::makeJacobianLearningPhase(c), nullptr);
}

namespace {

ex::CollisionLearningPhase::Config collisionConfig() {
  ex::CollisionLearningPhase::Config c;
  c.episodes = 4;
  c.back_off = Eigen::Vector2d(0.05, 0.1);
  c.spread = 0.05;
  c.push = Eigen::Vector2d(0.035, 0.07);
  c.push_q1 = 0.01;
  c.max_pushes = 8;
  c.test_images = 20;
  c.test_approaches = 3;
  c.near = Eigen::Vector2d(0.01, 0.2);
  c.timeout = 1.0;
  return c;
}

}  // namespace

TEST(CollisionLearningPhase, LearnsAtAThenTestsAtAAndBWithLearningOff) {
  Rig rig;
  const double touch_a = jac::degToRad(50 + 0.25 * 100);  // place A's q2: 75 deg
  rig.arm.q2_wall = touch_a;  // a fake obstacle where the box stands (the fake arm ignores boxes)
  ex::CollisionLearningPhase(collisionConfig()).run(rig.context);
  EXPECT_EQ(rig.perception.learning, (std::vector<bool>{true, false}));
  const auto sets = probesBySet(rig.progress.reports);
  EXPECT_EQ(sets.at("collision_test_a"), 20);
  EXPECT_EQ(sets.at("collision_test_b"), 20);
  EXPECT_GE(sets.at("collision_learning"), 4 * 3);  // start, >= 1 push, and the push again per approach
  // Every probe's verdict is waited for: lockstep with the learner.
  EXPECT_EQ(rig.perception.collisions_asked.size(), static_cast<std::size_t>(sets.at("collision_learning") + 40));
  // Boxes: cleared, A, cleared, B, cleared at the end; A and B beside link 2 and 0.2 m apart in the default scene.
  ASSERT_EQ(rig.scene.calls.size(), 5u);
  ASSERT_EQ(rig.scene.calls[1].size(), 1u);
  ASSERT_EQ(rig.scene.calls[3].size(), 1u);
  EXPECT_EQ(rig.scene.calls[1][0].name, "box_a");
  EXPECT_EQ(rig.scene.calls[3][0].name, "box_b");
  EXPECT_NEAR((rig.scene.calls[1][0].position - rig.scene.calls[3][0].position).norm(), 0.2, 0.005);
  EXPECT_TRUE(rig.scene.calls[4].empty());
  // A learning approach that hit the wall pushes once more, into it.
  int pushes_at_wall = 0;
  for (const ex::ArmStep& s : rig.arm.steps) pushes_at_wall += s.q_before[1] == touch_a && s.q_after[1] == touch_a;
  EXPECT_GE(pushes_at_wall, 1);
  EXPECT_TRUE(rig.progress.reports.back().phase_done);
}

TEST(CollisionLearningPhase, ASilentLearnerStopsThePhaseNamingTheTopic) {
  Rig rig;
  rig.perception.silent_learner = true;
  try {
    ex::CollisionLearningPhase(collisionConfig()).run(rig.context);
    FAIL() << "no exception";
  } catch (const ex::PortError& e) {
    EXPECT_NE(std::string(e.what()).find("collision_state"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("collision learner"), std::string::npos) << e.what();
  }
  EXPECT_EQ(rig.perception.collisions_asked.size(), static_cast<std::size_t>(ex::CollisionLearningPhase::kMaxMissingVerdicts));
  EXPECT_EQ(rig.progress.warnings.size(), static_cast<std::size_t>(ex::CollisionLearningPhase::kMaxMissingVerdicts));
}

TEST(CollisionLearningPhase, BoxBesideLink2StandsOnTheTableAtTheTouchPosture) {
  const ex::ObstaclePlacement box = ex::boxBesideLink2(visual_collision_learning::sim::SceneConfig(),
                                                       Eigen::Vector2d(0.0, M_PI / 2), 0.5, 0.01,
                                                       Eigen::Vector3d(0.1, 0.1, 0.2), "b");
  // q = (0, 90 deg): link 2 goes from (0.3, 0) along +y; its counter-clockwise side faces -x. Centre: 0.125
  // along the link, 0.025 (half width) + 0.01 + 0.05 off it, on the table (z = -0.06) by half its height.
  EXPECT_NEAR(box.position.x(), 0.3 - 0.085, 1e-12);
  EXPECT_NEAR(box.position.y(), 0.125, 1e-12);
  EXPECT_NEAR(box.position.z(), -0.06 + 0.1, 1e-12);
  EXPECT_NEAR(box.yaw, M_PI / 2, 1e-12);
  EXPECT_THROW(ex::boxBesideLink2(visual_collision_learning::sim::SceneConfig(), Eigen::Vector2d(0, 1), 1.5, 0.01,
                                  Eigen::Vector3d(0.1, 0.1, 0.2), "b"),
               ConfigError);
}

TEST(CollisionLearningPhase, ATurnedTestBoxKeepsItsGapToTheNearestCorner) {
  visual_collision_learning::sim::SceneConfig scene;
  scene.test_box.size = Eigen::Vector3d(0.10, 0.04, 0.2);
  scene.test_box.yaw = M_PI / 2;  // turned across the link: 0.10 of it now faces the link
  scene.test_box.along = 0.5;
  scene.test_box.gap = 0.01;
  const ex::ObstaclePlacement box = ex::testBoxAt(scene, Eigen::Vector2d(0.0, M_PI / 2), "b");
  // As above, but 0.05 (half of 0.10) off the link's side instead of half of 0.04.
  EXPECT_NEAR(box.position.x(), 0.3 - (0.025 + 0.01 + 0.05), 1e-12);
  EXPECT_NEAR(box.position.y(), 0.125, 1e-12);
  EXPECT_NEAR(box.yaw, M_PI, 1e-12);
  EXPECT_EQ(box.size, scene.test_box.size);
  scene.test_box.yaw = M_PI / 6;  // 0.5 * (0.10 sin 30 + 0.04 cos 30) across
  const ex::ObstaclePlacement slanted = ex::testBoxAt(scene, Eigen::Vector2d(0.0, M_PI / 2), "b");
  EXPECT_NEAR(slanted.position.x(), 0.3 - (0.025 + 0.01 + 0.5 * (0.05 + 0.04 * std::cos(M_PI / 6))), 1e-12);
  EXPECT_THROW(ex::boxBesideLink2(scene, Eigen::Vector2d(0, 1), 0.5, 0.01, scene.test_box.size, "b", 2.0), ConfigError);
}

namespace {

/// Every observation asked for once, in command order, each while at most `depth` commands were unobserved;
/// returns the most commands sent beyond an observation when it was asked for.
std::size_t checkPipelined(const std::vector<std::uint32_t>& asked, const std::vector<std::size_t>& sent_when_asked,
                           std::size_t depth) {
  EXPECT_EQ(asked.size(), sent_when_asked.size());
  std::size_t lead = 0;
  for (std::size_t k = 0; k < asked.size(); ++k) {
    if (k > 0) {
      EXPECT_GT(asked[k], asked[k - 1]) << "observations asked for out of order";
    }
    EXPECT_GE(sent_when_asked[k], asked[k]);
    lead = std::max(lead, sent_when_asked[k] - asked[k]);
  }
  EXPECT_LE(lead, depth - 1) << "more than " << depth << " commands unobserved";
  return lead;
}

}  // namespace

TEST(Pipelining, BodyAcquisitionSendsAheadAndStillAsksForEveryProbeInOrder) {
  Rig rig;
  rig.perception.arm = &rig.arm;
  rig.context.commands_in_flight = 4;
  ex::BodyAcquisitionPhase({30, 0.03, 0.05, 1.0}).run(rig.context);
  ASSERT_EQ(rig.arm.sent.size(), 60u);
  std::vector<std::uint32_t> probes;
  for (std::uint32_t id = 2; id <= 60; id += 2) probes.push_back(id);
  EXPECT_EQ(rig.perception.asked, probes);  // a burst loses nothing
  // The repositioning moves count too: a probe is waited for once its posture and probe are sent after it.
  EXPECT_EQ(checkPipelined(rig.perception.asked, rig.perception.sent_when_asked, 4), 2u);
  EXPECT_EQ(probesBySet(rig.progress.reports), (std::map<std::string, int>{{"body_acquisition", 30}}));
  EXPECT_TRUE(rig.progress.reports.back().phase_done);
  EXPECT_EQ(rig.progress.reports.back().index, 30u);
}

TEST(Pipelining, TheJacobianTourOnThePapersGridReportsEveryTestOnce) {
  Rig rig;
  rig.perception.arm = &rig.arm;
  rig.context.commands_in_flight = 4;
  ex::JacobianLearningPhase(jacobianConfig(5, 7)).run(rig.context);  // 11 x 11 nodes 5 and 10 deg apart
  EXPECT_EQ(rig.arm.sent.size(), 529u + 5 * 2 + 1 + 7);
  EXPECT_EQ(checkPipelined(rig.perception.asked, rig.perception.sent_when_asked, 4), 3u);
  EXPECT_EQ(probesBySet(rig.progress.reports),
            (std::map<std::string, int>{{"jacobian_learning", 484}, {"jacobian_prediction", 5}, {"jacobian_sequence", 7}}));
  EXPECT_EQ(rig.progress.reports.back().index, 484u + 5 + 7);
  EXPECT_EQ(rig.progress.reports.back().total, 484u + 5 + 7);
}

TEST(Pipelining, TheCollisionTestSetsSendAheadButLearningWaitsForEachVerdict) {
  Rig rig;
  rig.perception.arm = &rig.arm;
  rig.context.commands_in_flight = 4;
  rig.arm.q2_wall = jac::degToRad(50 + 0.25 * 100);
  ex::CollisionLearningPhase(collisionConfig()).run(rig.context);
  const auto sets = probesBySet(rig.progress.reports);
  const std::size_t learning = static_cast<std::size_t>(sets.at("collision_learning"));
  ASSERT_EQ(rig.perception.collisions_asked.size(), learning + 40);
  for (std::size_t k = 0; k < learning; ++k) {  // learning: lockstep, the verdict before the next command
    EXPECT_EQ(rig.perception.sent_when_asked[k], rig.perception.collisions_asked[k]);
  }
  const std::vector<std::uint32_t> tests(rig.perception.collisions_asked.begin() + learning,
                                         rig.perception.collisions_asked.end());
  const std::vector<std::size_t> sent(rig.perception.sent_when_asked.begin() + learning,
                                      rig.perception.sent_when_asked.end());
  EXPECT_EQ(checkPipelined(tests, sent, 4), 3u);
  EXPECT_EQ(sets.at("collision_test_a"), 20);
  EXPECT_EQ(sets.at("collision_test_b"), 20);
}

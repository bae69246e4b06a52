#include "visual_collision_learning/sim/simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

using visual_collision_learning::sim::ArmKinematics;
using visual_collision_learning::sim::Box;
using visual_collision_learning::sim::Command;
using visual_collision_learning::sim::ConfigError;
using visual_collision_learning::sim::JointVector;
using visual_collision_learning::sim::SceneConfig;
using visual_collision_learning::sim::Simulator;
using visual_collision_learning::sim::StepOutcome;

namespace {

constexpr double kDeg = M_PI / 180.0;
// Default scene: q_start = (25 deg, 100 deg), limits q1 in [0, 50 deg], q2 in [50 deg, 150 deg],
// max_substep = 0.5 deg.
const JointVector kStart(0.436332312999, 1.745329251994);
constexpr double kQ1Max = 0.872664625997;
constexpr double kQ2Min = 0.872664625997;
constexpr double kQ2Max = 2.617993877991;

Command relative(double dq1, double dq2) {
  Command c;
  c.mode = Command::Mode::kRelative;
  c.q = {dq1, dq2};
  return c;
}

Command absolute(double q1, double q2) {
  Command c;
  c.mode = Command::Mode::kAbsolute;
  c.q = {q1, q2};
  return c;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// A 2 cm x 2 cm x 10 cm post, axis-aligned, centred in the arm plane at 0.15 m from joint 1 at 48 deg:
/// (0.15 cos 48, 0.15 sin 48) = (0.100370, 0.111472). It is 15 mm clear of link 1 at q1 = 25 deg (link 1 is
/// 6 cm wide), and 11 cm from link 2. Sweeping q1 from 25 deg towards 42.2 deg (+0.3 rad, 35 sub-steps of
/// 0.3/35 rad = 0.491 deg), link 1's leading edge touches the post's corner at q1 = 31.05 deg: sub-step 12
/// (q1 = 30.893 deg) is 0.41 mm clear, sub-step 13 (q1 = 31.384 deg) penetrates by 0.85 mm (worked out with
/// the separating axis theorem on the two rectangles).
Box post() {
  Box box;
  box.name = "post";
  box.pose.translation() = Eigen::Vector3d(0.15 * std::cos(48 * kDeg), 0.15 * std::sin(48 * kDeg), 0.0);
  box.size = Eigen::Vector3d(0.02, 0.02, 0.10);
  return box;
}

/// A box around link 1's midpoint at posture q (overlaps the arm there).
Box boxOnLink1(const SceneConfig& config, const JointVector& q) {
  Box box;
  box.name = "on_link1";
  box.pose.translation() = ArmKinematics(config.arm).linkBoxPose(q, 0).translation();
  box.size = Eigen::Vector3d(0.04, 0.04, 0.04);
  return box;
}

void expectNothingMoved(const Simulator& sim, const StepOutcome& out, const JointVector& before) {
  EXPECT_FALSE(out.accepted);
  EXPECT_EQ(sim.q(), before);
  EXPECT_EQ(out.q_before, before);
  EXPECT_EQ(out.q_after, before);
  EXPECT_EQ(out.substeps_checked, 0);
  EXPECT_FALSE(out.blocked);
}

}  // namespace

TEST(Simulator, StartsAtTheConfiguredPosture) {
  Simulator sim{SceneConfig()};
  EXPECT_EQ(sim.q(), kStart);
  EXPECT_TRUE(sim.obstacles().empty());
  EXPECT_EQ(sim.framesRendered(), 0u);
  // Tool at joint 2 + 0.25 (cos 125, sin 125); joint 2 at 0.3 (cos 25, sin 25).
  EXPECT_NEAR(sim.poses().link2.translation().x(), 0.271892, 1e-6);
  EXPECT_NEAR(sim.poses().link2.translation().y(), 0.126785, 1e-6);
  EXPECT_NEAR(sim.poses().tool.translation().x(), 0.128498, 1e-6);
  EXPECT_NEAR(sim.poses().tool.translation().y(), 0.331573, 1e-6);
}

TEST(Simulator, ConstructorRejectsBadConfig) {
  SceneConfig config;
  config.arm.link_length[1] = -0.25;
  try {
    Simulator sim(config);
    FAIL() << "accepted a negative link length";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.parameter(), "arm.link_length[1]");
  }
}

TEST(Simulator, ConstructorRejectsObstacleOnTheStartPosture) {
  SceneConfig config;
  config.obstacles.push_back(boxOnLink1(config, kStart));
  try {
    Simulator sim(config);
    FAIL() << "accepted an obstacle overlapping the start posture";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.parameter(), "obstacles");
    EXPECT_TRUE(contains(e.what(), "on_link1")) << e.what();
  }
}

TEST(Simulator, FreeRelativeMoveReachesTheTarget) {
  Simulator sim{SceneConfig()};
  const StepOutcome out = sim.step(relative(0.1, -0.2));
  EXPECT_TRUE(out.accepted);
  EXPECT_FALSE(out.blocked);
  EXPECT_FALSE(out.clamped);
  EXPECT_FALSE(out.stopped_at_contact);
  EXPECT_TRUE(out.reason.empty()) << out.reason;
  EXPECT_EQ(out.q_before, kStart);
  EXPECT_NEAR(out.dq_commanded[0], 0.1, 1e-12);
  EXPECT_NEAR(out.dq_commanded[1], -0.2, 1e-12);
  // ceil(0.2 / 0.00872664626) = ceil(22.92) = 23 sub-steps.
  EXPECT_EQ(out.substeps_checked, 23);
  EXPECT_NEAR(sim.q()[0], 0.536332312999, 1e-12);
  EXPECT_NEAR(sim.q()[1], 1.545329251994, 1e-12);
  EXPECT_EQ(sim.q(), JointVector(kStart[0] + 0.1, kStart[1] - 0.2));
  EXPECT_EQ(out.q_after, sim.q());
  EXPECT_FALSE(out.contact.in_contact);
}

TEST(Simulator, ZeroMoveChecksOneSubstep) {
  Simulator sim{SceneConfig()};
  const StepOutcome out = sim.step(relative(0.0, 0.0));
  EXPECT_TRUE(out.accepted);
  EXPECT_EQ(out.substeps_checked, 1);
  EXPECT_EQ(sim.q(), kStart);
}

TEST(Simulator, AbsoluteMoveReachesThePosture) {
  Simulator sim{SceneConfig()};
  const StepOutcome out = sim.step(absolute(0.2, 1.5));
  EXPECT_TRUE(out.accepted);
  EXPECT_FALSE(out.clamped);
  EXPECT_NEAR(out.dq_commanded[0], 0.2 - 0.436332312999, 1e-12);
  EXPECT_NEAR(out.dq_commanded[1], 1.5 - 1.745329251994, 1e-12);
  // The commanded posture exactly, not just close to it.
  EXPECT_EQ(sim.q(), JointVector(0.2, 1.5));
  // A second identical absolute command moves nothing.
  const StepOutcome again = sim.step(absolute(0.2, 1.5));
  EXPECT_TRUE(again.accepted);
  EXPECT_NEAR(again.dq_commanded.norm(), 0.0, 1e-12);
  EXPECT_NEAR(sim.q()[0], 0.2, 1e-12);
}

TEST(Simulator, RelativeTargetBeyondTheLimitIsClamped) {
  Simulator sim{SceneConfig()};
  // 25 deg + 1 rad = 82.3 deg > 50 deg.
  const StepOutcome out = sim.step(relative(1.0, 0.0));
  EXPECT_TRUE(out.accepted);
  EXPECT_TRUE(out.clamped);
  EXPECT_FALSE(out.blocked);
  EXPECT_TRUE(contains(out.reason, "clamped")) << out.reason;
  EXPECT_EQ(sim.q()[0], kQ1Max);
  EXPECT_EQ(sim.q()[1], kStart[1]);
  EXPECT_NEAR(out.dq_commanded[0], kQ1Max - kStart[0], 1e-12);
  EXPECT_EQ(out.dq_commanded[1], 0.0);
  // 25 deg to 50 deg in 0.5 deg sub-steps.
  EXPECT_EQ(out.substeps_checked, 50);
}

TEST(Simulator, AbsoluteTargetBeyondBothLimitsIsClamped) {
  Simulator sim{SceneConfig()};
  const StepOutcome out = sim.step(absolute(-1.0, 4.0));
  EXPECT_TRUE(out.accepted);
  EXPECT_TRUE(out.clamped);
  EXPECT_TRUE(contains(out.reason, "clamped to the joint limits")) << out.reason;
  EXPECT_EQ(sim.q()[0], 0.0);
  EXPECT_EQ(sim.q()[1], kQ2Max);
  EXPECT_TRUE(ArmKinematics(sim.config().arm).withinLimits(sim.q()));
  // And the lower limit of joint 2.
  const StepOutcome low = sim.step(relative(0.0, -3.0));
  EXPECT_TRUE(low.clamped);
  EXPECT_EQ(sim.q()[1], kQ2Min);
}

TEST(Simulator, ClampedMoveEndsExactlyOnTheLimits) {
  // In floating point 0.3 + (q1_max - 0.3) = q1_max + 1 ulp and 2.0 + (q2_min - 2.0) = q2_min - 1 ulp: the last
  // sub-step must land on the clamped target itself, or the arm ends just outside its joint range.
  Simulator sim{SceneConfig()};
  ASSERT_TRUE(sim.step(absolute(0.3, 2.0)).accepted);
  EXPECT_EQ(sim.q(), JointVector(0.3, 2.0));
  const StepOutcome out = sim.step(relative(1.0, -3.0));
  EXPECT_TRUE(out.clamped);
  EXPECT_EQ(sim.q()[0], kQ1Max);
  EXPECT_EQ(sim.q()[1], kQ2Min);
  EXPECT_TRUE(ArmKinematics(sim.config().arm).withinLimits(sim.q()));
  // Pushing further against the limits moves nothing and is not a move at all.
  const StepOutcome push = sim.step(relative(0.1, -0.1));
  EXPECT_TRUE(push.clamped);
  EXPECT_EQ(push.dq_commanded, JointVector::Zero());
  EXPECT_EQ(sim.q(), JointVector(kQ1Max, kQ2Min));
}

TEST(Simulator, RefusesNaN) {
  Simulator sim{SceneConfig()};
  const StepOutcome out = sim.step(relative(std::numeric_limits<double>::quiet_NaN(), 0.1));
  expectNothingMoved(sim, out, kStart);
  EXPECT_TRUE(contains(out.reason, "q[0] is not finite")) << out.reason;
  const StepOutcome absolute_nan = sim.step(absolute(0.3, std::numeric_limits<double>::quiet_NaN()));
  expectNothingMoved(sim, absolute_nan, kStart);
  EXPECT_TRUE(contains(absolute_nan.reason, "q[1] is not finite")) << absolute_nan.reason;
}

TEST(Simulator, RefusesInfinity) {
  Simulator sim{SceneConfig()};
  // Infinity would otherwise be clamped into a legal posture: it must be refused, not clamped.
  const StepOutcome out = sim.step(relative(0.0, -std::numeric_limits<double>::infinity()));
  expectNothingMoved(sim, out, kStart);
  EXPECT_FALSE(out.clamped);
  EXPECT_TRUE(contains(out.reason, "q[1] is not finite")) << out.reason;
}

TEST(Simulator, RefusesWrongNumberOfJoints) {
  Simulator sim{SceneConfig()};
  for (const std::vector<double>& q : {std::vector<double>{}, std::vector<double>{0.1},
                                       std::vector<double>{0.1, 0.1, 0.1}}) {
    Command c;
    c.q = q;
    const StepOutcome out = sim.step(c);
    expectNothingMoved(sim, out, kStart);
    EXPECT_EQ(out.reason, "expected 2 joint values, got " + std::to_string(q.size()));
  }
}

TEST(Simulator, BlockedCommandLeavesThePostureExactlyUnchanged) {
  Simulator sim{SceneConfig()};
  std::string message;
  ASSERT_TRUE(sim.setObstacles({post()}, &message)) << message;
  EXPECT_EQ(message, "set 1 obstacle(s)");

  const StepOutcome out = sim.step(relative(0.3, 0.0));
  EXPECT_TRUE(out.accepted);
  EXPECT_TRUE(out.blocked);
  EXPECT_FALSE(out.stopped_at_contact);
  EXPECT_FALSE(out.clamped);
  // Paper, Eq. 6: x(t + dt) = x(t), bit for bit.
  EXPECT_EQ(sim.q(), kStart);
  EXPECT_EQ(out.q_after, kStart);
  EXPECT_EQ(out.q_before, kStart);
  EXPECT_NEAR(out.dq_commanded[0], 0.3, 1e-12);
  // The first colliding sub-step is the 13th of 35 (see post()).
  EXPECT_EQ(out.substeps_checked, 13);
  EXPECT_TRUE(contains(out.contact_note, "blocked: link1 would hit post")) << out.contact_note;
  EXPECT_TRUE(out.reason.empty()) << out.reason;

  ASSERT_TRUE(out.contact.in_contact);
  EXPECT_EQ(out.contact.link, 0);
  EXPECT_EQ(out.contact.obstacle, 0);
  // The contact point is on the post's surface (within Bullet's 1 mm margin), in link 1's z range.
  const Eigen::Vector3d local = out.contact.point - post().pose.translation();
  EXPECT_LE(std::abs(local.x()), 0.011) << out.contact.point.transpose();
  EXPECT_LE(std::abs(local.y()), 0.011) << out.contact.point.transpose();
  EXPECT_LE(std::abs(local.z()), 0.016) << out.contact.point.transpose();
  EXPECT_GE(std::max(std::abs(local.x()), std::abs(local.y())), 0.008) << "not on a side face";
  // Link 1's leading edge reaches the post's lower-right corner (x = 0.11037, y = 0.10147) first.
  EXPECT_NEAR(out.contact.point.x(), 0.110370, 0.002);
  EXPECT_NEAR(out.contact.point.y(), 0.101472, 0.002);

  // Repeating the command is blocked again, and still does not move the arm.
  const StepOutcome again = sim.step(relative(0.3, 0.0));
  EXPECT_TRUE(again.blocked);
  EXPECT_EQ(sim.q(), kStart);
}

TEST(Simulator, ContactNamesTheObstacleThatWasHit) {
  Simulator sim{SceneConfig()};
  Box far = post();
  far.name = "far";
  far.pose.translation() = Eigen::Vector3d(-0.3, -0.3, 0.0);
  ASSERT_TRUE(sim.setObstacles({far, post()}, nullptr));
  const StepOutcome out = sim.step(relative(0.3, 0.0));
  EXPECT_TRUE(out.blocked);
  EXPECT_EQ(out.contact.link, 0);
  EXPECT_EQ(out.contact.obstacle, 1);
  EXPECT_TRUE(contains(out.contact_note, "would hit post")) << out.contact_note;
  EXPECT_TRUE(out.reason.empty()) << out.reason;
}

TEST(Simulator, MovingAwayFromAnObstacleIsFree) {
  Simulator sim{SceneConfig()};
  ASSERT_TRUE(sim.setObstacles({post()}, nullptr));
  const StepOutcome out = sim.step(relative(-0.3, 0.0));
  EXPECT_TRUE(out.accepted);
  EXPECT_FALSE(out.blocked);
  EXPECT_NEAR(sim.q()[0], kStart[0] - 0.3, 1e-12);
}

TEST(Simulator, StopAtContactStopsAtTheLastFreeSubstep) {
  SceneConfig config;
  config.stop_at_contact = true;
  config.obstacles = {post()};
  Simulator sim(config);
  const StepOutcome out = sim.step(relative(0.3, 0.0));
  EXPECT_TRUE(out.accepted);
  EXPECT_TRUE(out.blocked);
  EXPECT_TRUE(out.stopped_at_contact);
  EXPECT_TRUE(contains(out.contact_note, "stopped at contact of link1 with post")) << out.contact_note;
  EXPECT_TRUE(out.reason.empty()) << out.reason;
  EXPECT_EQ(out.contact.link, 0);
  EXPECT_EQ(out.contact.obstacle, 0);
  EXPECT_EQ(out.substeps_checked, 13);
  // Sub-step 12 of 35: q1 = 25 deg + 12 * 0.3 / 35 rad = 30.893 deg; q2 untouched.
  const double substep = 0.3 / 35;
  EXPECT_NEAR(sim.q()[0], kStart[0] + 12 * substep, 1e-12);
  EXPECT_EQ(sim.q()[1], kStart[1]);
  EXPECT_GT(sim.q()[0], kStart[0]);
  EXPECT_LT(sim.q()[0], kStart[0] + 0.3);
  EXPECT_EQ(out.q_after, sim.q());

  // The arm rests where it stopped: a zero move there is free.
  const StepOutcome stay = sim.step(relative(0.0, 0.0));
  EXPECT_FALSE(stay.blocked);
  // One further sub-step along the command collides, and (stopping at contact) moves nothing.
  const JointVector stopped = sim.q();
  const StepOutcome further = sim.step(relative(substep, 0.0));
  EXPECT_TRUE(further.blocked);
  EXPECT_EQ(further.substeps_checked, 1);
  EXPECT_EQ(sim.q(), stopped);
}

TEST(Simulator, CommandSucceedsOnceTheObstacleIsRemoved) {
  Simulator sim{SceneConfig()};
  ASSERT_TRUE(sim.setObstacles({post()}, nullptr));
  ASSERT_TRUE(sim.step(relative(0.3, 0.0)).blocked);
  std::string message;
  ASSERT_TRUE(sim.setObstacles({}, &message)) << message;
  EXPECT_EQ(message, "set 0 obstacle(s)");
  EXPECT_TRUE(sim.obstacles().empty());
  const StepOutcome out = sim.step(relative(0.3, 0.0));
  EXPECT_TRUE(out.accepted);
  EXPECT_FALSE(out.blocked);
  EXPECT_EQ(out.substeps_checked, 35);
  EXPECT_NEAR(sim.q()[0], kStart[0] + 0.3, 1e-12);
  EXPECT_EQ(sim.q()[1], kStart[1]);
}

TEST(Simulator, SecondLinkIsCheckedToo) {
  // Link 2 at the start points along 125 deg from joint 2.
  Simulator sim{SceneConfig()};
  Box box;
  box.name = "elbow_post";
  const Eigen::Vector3d joint2 = sim.poses().link2.translation();
  // 20 deg off link 2's axis, 0.15 m from joint 2: 0.15 sin 20 = 51 mm from the axis, 12 mm clear of link 2
  // (half width 25 mm, post half extent across it 0.01 (|cos 125| + |sin 125|) = 14 mm). Rotating joint 2
  // by +30 deg swings link 2 through it.
  box.pose.translation() = joint2 + 0.15 * Eigen::Vector3d(std::cos(145 * kDeg), std::sin(145 * kDeg), 0.0);
  box.pose.translation().z() = 0.03;  // at link 2's height, above link 1
  box.size = Eigen::Vector3d(0.02, 0.02, 0.02);
  ASSERT_TRUE(sim.setObstacles({box}, nullptr));
  const StepOutcome out = sim.step(relative(0.0, 30 * kDeg));
  EXPECT_TRUE(out.blocked);
  EXPECT_EQ(out.contact.link, 1);
  EXPECT_EQ(out.contact.obstacle, 0);
  EXPECT_TRUE(contains(out.contact_note, "link2 would hit elbow_post")) << out.contact_note;
  EXPECT_TRUE(out.reason.empty()) << out.reason;
  EXPECT_EQ(sim.q(), kStart);
}

TEST(Simulator, ObstacleAboveTheArmDoesNotBlock) {
  // The same post as post(), but lifted clear above link 2 (top of the arm at z = 0.045 m).
  Simulator sim{SceneConfig()};
  Box lifted = post();
  lifted.pose.translation().z() = 0.1;
  ASSERT_TRUE(sim.setObstacles({lifted}, nullptr));
  const StepOutcome out = sim.step(relative(0.3, 0.0));
  EXPECT_FALSE(out.blocked);
  EXPECT_NEAR(sim.q()[0], kStart[0] + 0.3, 1e-12);
}

TEST(Simulator, SetObstaclesRefusesAnOverlapAndKeepsTheOldOnes) {
  Simulator sim{SceneConfig()};
  ASSERT_TRUE(sim.setObstacles({post()}, nullptr));
  std::string message;
  EXPECT_FALSE(sim.setObstacles({boxOnLink1(sim.config(), sim.q())}, &message));
  EXPECT_TRUE(contains(message, "obstacle 'on_link1' overlaps link1")) << message;
  EXPECT_TRUE(contains(message, "obstacles unchanged")) << message;
  ASSERT_EQ(sim.obstacles().size(), 1u);
  EXPECT_EQ(sim.obstacles()[0].name, "post");
  // The old obstacle is still in the collision world, not just in the list.
  EXPECT_TRUE(sim.step(relative(0.3, 0.0)).blocked);
  EXPECT_EQ(sim.q(), kStart);
}

TEST(Simulator, SetObstaclesRefusesABadSize) {
  Simulator sim{SceneConfig()};
  ASSERT_TRUE(sim.setObstacles({post()}, nullptr));
  Box flat = post();
  flat.name = "flat";
  flat.pose.translation() = Eigen::Vector3d(0.4, 0.4, 0.0);
  flat.size.z() = 0.0;
  std::string message;
  EXPECT_FALSE(sim.setObstacles({post(), flat}, &message));
  EXPECT_TRUE(contains(message, "obstacles[1].size[2]")) << message;
  flat.size = Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0.1, 0.1);
  EXPECT_FALSE(sim.setObstacles({flat}, &message));
  EXPECT_TRUE(contains(message, "obstacles[0].size[0]")) << message;
  ASSERT_EQ(sim.obstacles().size(), 1u);
  EXPECT_EQ(sim.obstacles()[0].name, "post");
}

#include "visual_collision_learning/arm_interface/motion_monitor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace arm = visual_collision_learning::arm_interface;

namespace {

arm::ArmInterfaceConfig twoJoints() {
  arm::ArmInterfaceConfig c;
  c.joint_names = {"shoulder", "elbow"};
  c.q_min = {0.0, 0.8};
  c.q_max = {0.9, 2.6};
  c.position_tolerance = 0.005;
  c.still_threshold = 0.002;
  c.settle_time = 0.5;
  c.timeout = 4.0;
  c.frame_timeout = 1.0;
  return c;
}

arm::ArmCommand command(std::uint32_t id, int mode, std::vector<double> q) {
  arm::ArmCommand c;
  c.id = id;
  c.mode = mode;
  c.q = std::move(q);
  return c;
}

std::string configErrorParameter(const arm::ArmInterfaceConfig& c) {
  try {
    c.validate();
  } catch (const visual_collision_learning::ConfigError& e) {
    return e.parameter();
  }
  return "";
}

}  // namespace

TEST(ArmInterfaceConfig, NamesTheBadField) {
  EXPECT_EQ(configErrorParameter(twoJoints()), "");
  arm::ArmInterfaceConfig c = twoJoints();
  c.joint_names = {};
  EXPECT_EQ(configErrorParameter(c), "joint_names");
  c = twoJoints();
  c.joint_names = {"a", "a"};
  EXPECT_EQ(configErrorParameter(c), "joint_names");
  c = twoJoints();
  c.q_max = {0.9};
  EXPECT_EQ(configErrorParameter(c), "q_max");
  c = twoJoints();
  c.q_min = {1.0, 0.8};  // above q_max[0]
  EXPECT_EQ(configErrorParameter(c), "q_min");
  c = twoJoints();
  c.q_min[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(configErrorParameter(c), "q_min");
  c = twoJoints();
  c.position_tolerance = 0.0;
  EXPECT_EQ(configErrorParameter(c), "position_tolerance");
  c = twoJoints();
  c.still_threshold = -1.0;
  EXPECT_EQ(configErrorParameter(c), "still_threshold");
  c = twoJoints();
  c.timeout = 0.4;  // below settle_time: a stop could never be told from a timeout
  EXPECT_EQ(configErrorParameter(c), "timeout");
  c = twoJoints();
  c.frame_timeout = 0.0;
  EXPECT_EQ(configErrorParameter(c), "frame_timeout");
}

TEST(OrderJoints, FollowsJointNamesAndRefusesNaN) {
  std::string error;
  const auto q = arm::orderJoints({"gripper", "elbow", "shoulder"}, {0.01, 1.5, 0.2}, {"shoulder", "elbow"}, error);
  ASSERT_TRUE(q);
  EXPECT_EQ(*q, (std::vector<double>{0.2, 1.5}));

  EXPECT_FALSE(arm::orderJoints({"shoulder"}, {0.2}, {"shoulder", "elbow"}, error));
  EXPECT_EQ(error, "no joint 'elbow' (joint_names)");
  EXPECT_FALSE(arm::orderJoints({"shoulder", "elbow"}, {0.2}, {"shoulder", "elbow"}, error));
  EXPECT_EQ(error, "2 names but 1 positions");
  EXPECT_FALSE(arm::orderJoints({"shoulder", "elbow"}, {0.2, std::nan("")}, {"shoulder", "elbow"}, error));
  EXPECT_NE(error.find("joint 'elbow' reads"), std::string::npos) << error;
}

TEST(MotionMonitor, RelativeCommandReachedWithinTolerance) {
  arm::MotionMonitor m(twoJoints());
  const auto start = m.begin(command(7, arm::ArmCommand::kRelative, {0.1, -0.2}), {0.4, 1.7}, 100, 0.0);
  ASSERT_TRUE(start.accepted);
  EXPECT_DOUBLE_EQ(start.target[0], 0.5);
  EXPECT_DOUBLE_EQ(start.target[1], 1.5);
  EXPECT_TRUE(m.active());
  EXPECT_FALSE(m.update({0.45, 1.6}, 200, 0.1));     // on the way
  const auto done = m.update({0.497, 1.504}, 300, 0.2);  // 3 and 4 mrad off: within 5 mrad
  ASSERT_TRUE(done);
  EXPECT_FALSE(m.active());
  EXPECT_EQ(done->id, 7u);
  EXPECT_TRUE(done->accepted);
  EXPECT_FALSE(done->clamped);
  EXPECT_EQ(done->reason, "");
  EXPECT_EQ(done->q_before, (std::vector<double>{0.4, 1.7}));
  EXPECT_EQ(done->q_after, (std::vector<double>{0.497, 1.504}));
  EXPECT_NEAR(done->dq_commanded[0], 0.1, 1e-12);
  EXPECT_NEAR(done->dq_commanded[1], -0.2, 1e-12);
  EXPECT_EQ(done->settle_stamp_ns, 300);
  EXPECT_FALSE(m.update({0.5, 1.5}, 400, 0.3));  // idle: nothing more to answer
}

TEST(MotionMonitor, AbsoluteCommandClampedToTheLimits) {
  arm::MotionMonitor m(twoJoints());
  const auto start = m.begin(command(3, arm::ArmCommand::kAbsolute, {1.2, 0.5}), {0.4, 1.7}, 0, 0.0);
  ASSERT_TRUE(start.accepted);
  EXPECT_EQ(start.target, (std::vector<double>{0.9, 0.8}));
  const auto done = m.update({0.9, 0.8}, 10, 1.0);
  ASSERT_TRUE(done);
  EXPECT_TRUE(done->clamped);
  EXPECT_NEAR(done->dq_commanded[0], 0.5, 1e-12);   // 0.9 - 0.4: the displacement after clamping
  EXPECT_NEAR(done->dq_commanded[1], -0.9, 1e-12);  // 0.8 - 1.7
  EXPECT_EQ(done->reason,
            "target shoulder 1.2000, elbow 0.5000 rad clamped to the joint limits: shoulder 0.9000, elbow 0.8000");
}

TEST(MotionMonitor, StoppedShortAfterSettleTime) {
  arm::MotionMonitor m(twoJoints());
  ASSERT_TRUE(m.begin(command(1, arm::ArmCommand::kRelative, {0.0, 0.3}), {0.4, 1.7}, 0, 0.0).accepted);
  EXPECT_FALSE(m.update({0.4, 1.8}, 1, 0.1));    // moving
  EXPECT_FALSE(m.update({0.4, 1.9}, 2, 0.2));    // still moving: the still clock restarts at 0.2 s
  EXPECT_FALSE(m.update({0.4, 1.901}, 3, 0.5));  // 1 mrad: below still_threshold, still for 0.3 s only
  const auto done = m.update({0.4, 1.9005}, 4, 0.71);  // still for 0.51 s: blocked 0.1 rad short
  ASSERT_TRUE(done);
  EXPECT_TRUE(done->accepted);
  EXPECT_EQ(done->q_after, (std::vector<double>{0.4, 1.9005}));
  EXPECT_NEAR(done->dq_commanded[1], 0.3, 1e-12);  // what was asked, not what happened
  EXPECT_EQ(done->settle_stamp_ns, 4);
  EXPECT_EQ(done->reason, "stopped short of the target (still for 0.50 s): elbow 0.0995 rad from it");
}

TEST(MotionMonitor, TimesOutFromTheLastReading) {
  arm::MotionMonitor m(twoJoints());
  ASSERT_TRUE(m.begin(command(2, arm::ArmCommand::kAbsolute, {0.8, 1.0}), {0.1, 2.0}, 5, 10.0).accepted);
  // Creeping on: more than still_threshold between readings, never within tolerance.
  double q0 = 0.1;
  for (int k = 1; k <= 30; ++k) {
    q0 += 0.003;
    EXPECT_FALSE(m.update({q0, 2.0}, 5 + k, 10.0 + 0.1 * k));
  }
  EXPECT_FALSE(m.expire(13.9));
  const auto done = m.expire(14.0);
  ASSERT_TRUE(done);
  EXPECT_FALSE(m.active());
  EXPECT_EQ(done->settle_stamp_ns, 35);
  EXPECT_NEAR(done->q_after[0], 0.19, 1e-12);
  EXPECT_EQ(done->reason, "timed out after 4.00 s: elbow 1.0000 rad from it");
}

TEST(MotionMonitor, RefusesBadCommandsAndMovesNothing) {
  arm::MotionMonitor m(twoJoints());
  const std::vector<double> q{0.4, 1.7};
  auto s = m.begin(command(4, 2, {0.0, 0.0}), q, 9, 0.0);
  EXPECT_FALSE(s.accepted);
  EXPECT_EQ(s.refusal.reason, "unknown mode 2 (0 RELATIVE, 1 ABSOLUTE)");
  s = m.begin(command(5, arm::ArmCommand::kRelative, {0.1}), q, 9, 0.0);
  EXPECT_FALSE(s.accepted);
  EXPECT_EQ(s.refusal.reason, "expected 2 joint values, got 1");
  s = m.begin(command(6, arm::ArmCommand::kAbsolute, {0.1, std::numeric_limits<double>::infinity()}), q, 9, 0.0);
  EXPECT_FALSE(s.accepted);
  EXPECT_EQ(s.refusal.reason, "q[1] is not finite");
  EXPECT_EQ(s.refusal.id, 6u);
  EXPECT_EQ(s.refusal.q_before, q);
  EXPECT_EQ(s.refusal.q_after, q);
  EXPECT_EQ(s.refusal.dq_commanded, (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(s.refusal.settle_stamp_ns, 9);
  EXPECT_TRUE(s.target.empty());
  EXPECT_FALSE(m.active());
}

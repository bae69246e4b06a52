#include "../../src/nodelets/arm_interface_conversions.h"

#include <gtest/gtest.h>

namespace vcl = visual_collision_learning;

TEST(ArmInterfaceConversions, MotorCommandKeepsIdModeAndValues) {
  vcl::MotorCommand m;
  m.id = 42;
  m.mode = vcl::MotorCommand::ABSOLUTE;
  m.q = {0.3, 1.9};
  const vcl::arm_interface::ArmCommand c = vcl::toArmCommand(m);
  EXPECT_EQ(c.id, 42u);
  EXPECT_EQ(c.mode, vcl::arm_interface::ArmCommand::kAbsolute);
  EXPECT_EQ(c.q, m.q);
  m.mode = vcl::MotorCommand::RELATIVE;
  EXPECT_EQ(vcl::toArmCommand(m).mode, vcl::arm_interface::ArmCommand::kRelative);
}

TEST(ArmInterfaceConversions, StepResultCarriesTheAnswer) {
  vcl::arm_interface::StepAnswer a;
  a.id = 9;
  a.accepted = true;
  a.clamped = true;
  a.reason = "clamped";
  a.q_before = {0.1, 1.0};
  a.q_after = {0.2, 1.1};
  a.dq_commanded = {0.1, 0.2};
  std_msgs::Header header;
  header.stamp = ros::Time(12, 500);
  header.frame_id = "camera";
  const vcl::StepResultConstPtr r = vcl::toStepResult(a, header);
  EXPECT_EQ(r->header.stamp, ros::Time(12, 500));
  EXPECT_EQ(r->header.frame_id, "camera");
  EXPECT_EQ(r->id, 9u);
  EXPECT_TRUE(r->accepted);
  EXPECT_TRUE(r->clamped);
  EXPECT_EQ(r->reason, "clamped");
  EXPECT_EQ(r->q_before, a.q_before);
  EXPECT_EQ(r->q_after, a.q_after);
  EXPECT_EQ(r->dq_commanded, a.dq_commanded);
}

TEST(ArmInterfaceConversions, PositionCommandIsTheTargetInOrder) {
  const std_msgs::Float64MultiArrayConstPtr m = vcl::toPositionCommand({0.5, 1.25, -0.75});
  EXPECT_EQ(m->data, (std::vector<double>{0.5, 1.25, -0.75}));
  ASSERT_EQ(m->layout.dim.size(), 1u);
  EXPECT_EQ(m->layout.dim[0].label, "joints");
  EXPECT_EQ(m->layout.dim[0].size, 3u);
  EXPECT_EQ(m->layout.data_offset, 0u);
}

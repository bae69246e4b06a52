#include "visual_collision_learning/vision/command_frame_pairer.h"

#include <gtest/gtest.h>

namespace vcl = visual_collision_learning::vision;

namespace {

using Pairer = vcl::CommandFramePairer<int>;

vcl::StepInfo step(std::uint32_t id, std::int64_t stamp, double q_before, double q_after) {
  vcl::StepInfo s;
  s.id = id;
  s.stamp_ns = stamp;
  s.q_before = Eigen::Vector2d(q_before, 0);
  s.q_after = Eigen::Vector2d(q_after, 0);
  s.dq_commanded = s.q_after - s.q_before;
  return s;
}

std::shared_ptr<const int> frame(int v) { return std::make_shared<const int>(v); }

}  // namespace

TEST(CommandFramePairer, PairsConsecutiveStepsFramesFirst) {
  Pairer p(0, 1e-9);
  p.addFrame(100, frame(1));
  p.addStep(step(1, 100, 0.0, 1.0));
  EXPECT_TRUE(p.takePairs().empty());  // the first command has no before frame
  EXPECT_EQ(p.takeDropped().size(), 1u);
  p.addFrame(200, frame(2));
  p.addStep(step(2, 200, 1.0, 1.1));
  const auto pairs = p.takePairs();
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].step.id, 2u);
  EXPECT_EQ(*pairs[0].before, 1);
  EXPECT_EQ(*pairs[0].after, 2);
  EXPECT_EQ(pairs[0].before_stamp_ns, 100);
}

TEST(CommandFramePairer, StepsBeforeTheirFrames) {
  Pairer p(0, 1e-9);
  p.addStep(step(1, 100, 0.0, 1.0));
  p.addStep(step(2, 200, 1.0, 1.1));
  EXPECT_TRUE(p.takePairs().empty());
  p.addFrame(100, frame(1));
  EXPECT_TRUE(p.takePairs().empty());
  p.addFrame(200, frame(2));
  const auto pairs = p.takePairs();
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(*pairs[0].after, 2);
}

TEST(CommandFramePairer, BrokenChainIsDroppedWithAReason) {
  Pairer p(0, 1e-6);
  p.addFrame(100, frame(1));
  p.addStep(step(1, 100, 0.0, 1.0));
  p.addFrame(200, frame(2));
  p.addStep(step(2, 200, 1.5, 1.6));  // the arm was at 1.0, not 1.5: something moved it in between
  EXPECT_TRUE(p.takePairs().empty());
  const auto dropped = p.takeDropped();
  ASSERT_EQ(dropped.size(), 2u);
  EXPECT_NE(dropped[1].reason.find("moved between"), std::string::npos);
}

TEST(CommandFramePairer, RefusedStepKeepsTheReference) {
  Pairer p(0, 1e-9);
  p.addFrame(100, frame(1));
  p.addStep(step(1, 100, 0.0, 1.0));
  p.addFrame(150, frame(9));
  vcl::StepInfo refused = step(2, 150, 1.0, 1.0);
  refused.accepted = false;
  p.addStep(refused);
  p.addFrame(200, frame(2));
  p.addStep(step(3, 200, 1.0, 1.2));
  const auto pairs = p.takePairs();
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(*pairs[0].before, 1);
}

TEST(CommandFramePairer, ToleranceFindsTheNextFrameOfARealCamera) {
  Pairer p(50, 1e-9);
  p.addFrame(130, frame(1));
  p.addStep(step(1, 100, 0.0, 1.0));
  p.addFrame(240, frame(2));
  p.addStep(step(2, 200, 1.0, 1.1));
  const auto pairs = p.takePairs();
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(*pairs[0].before, 1);
  EXPECT_EQ(*pairs[0].after, 2);
}

TEST(CommandFramePairer, MissingFrameIsDroppedOnceLaterFramesArrive) {
  Pairer p(0, 1e-9);
  p.addStep(step(1, 100, 0.0, 1.0));
  p.addFrame(300, frame(3));
  const auto dropped = p.takeDropped();
  ASSERT_EQ(dropped.size(), 1u);
  EXPECT_EQ(dropped[0].step.id, 1u);
}

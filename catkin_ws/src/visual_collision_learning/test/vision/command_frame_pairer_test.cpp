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

namespace {

// A pairer on a clock the test moves: the reorder wait is 100 ns, at most 3 later steps pending.
struct ClockedPairer {
  std::int64_t now = 0;
  Pairer p{0, 1e-9, 16, 100, 3, [this] { return now; }};
};

}  // namespace

TEST(CommandFramePairer, StepsSwappedInTransitArePairedInTheirOrder) {
  ClockedPairer c;
  c.p.addFrame(100, frame(1));
  c.p.addStep(step(1, 100, 0.0, 1.0));
  c.p.addFrame(200, frame(2));
  c.p.addFrame(300, frame(3));
  c.p.addStep(step(3, 300, 1.1, 1.2));  // before step 2: it waits
  EXPECT_TRUE(c.p.takePairs().empty());
  EXPECT_EQ(c.p.pendingSteps(), 1u);
  c.p.addStep(step(2, 200, 1.0, 1.1));
  const auto pairs = c.p.takePairs();
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].step.id, 2u);
  EXPECT_EQ(*pairs[0].before, 1);
  EXPECT_EQ(*pairs[0].after, 2);
  EXPECT_EQ(pairs[1].step.id, 3u);
  EXPECT_EQ(*pairs[1].before, 2);
  EXPECT_EQ(*pairs[1].after, 3);
  EXPECT_EQ(c.p.takeDropped().size(), 1u);  // only the first command's (no before frame)
}

TEST(CommandFramePairer, AStepWhosePredecessorNeverComesGoesAfterTheWait) {
  ClockedPairer c;
  c.p.addFrame(100, frame(1));
  c.p.addStep(step(1, 100, 0.0, 1.0));
  c.p.takeDropped();
  c.p.addFrame(300, frame(3));
  c.p.addStep(step(3, 300, 1.0, 1.2));  // step 2 was lost
  c.now = 99;
  c.p.poll();
  EXPECT_EQ(c.p.pendingSteps(), 1u);
  c.now = 100;
  c.p.poll();
  EXPECT_EQ(c.p.pendingSteps(), 0u);
  const auto pairs = c.p.takePairs();
  ASSERT_EQ(pairs.size(), 1u);  // the arm did not move in between: still a pair
  EXPECT_EQ(pairs[0].step.id, 3u);
  EXPECT_EQ(*pairs[0].before, 1);
}

TEST(CommandFramePairer, AGapStopsWaitingWhenTooManyLaterStepsPile) {
  ClockedPairer c;
  c.p.addFrame(100, frame(1));
  c.p.addStep(step(1, 100, 0.0, 1.0));
  for (int k = 3; k <= 5; ++k) {
    c.p.addFrame(k * 100, frame(k));
    c.p.addStep(step(static_cast<std::uint32_t>(k), k * 100, 1.0 + 0.1 * (k - 3), 1.1 + 0.1 * (k - 3)));
  }
  EXPECT_EQ(c.p.pendingSteps(), 3u);  // 3, 4, 5 wait for 2 (the clock never moves)
  c.p.addFrame(600, frame(6));
  c.p.addStep(step(6, 600, 1.3, 1.4));  // a 4th: waiting is over
  EXPECT_EQ(c.p.pendingSteps(), 0u);
  EXPECT_EQ(c.p.takePairs().size(), 4u);
}

TEST(CommandFramePairer, AStepLaterThanTheWaitIsDroppedWithAReason) {
  ClockedPairer c;
  c.p.addFrame(100, frame(1));
  c.p.addStep(step(1, 100, 0.0, 1.0));
  c.p.addFrame(200, frame(2));
  c.p.addFrame(300, frame(3));
  c.p.addStep(step(3, 300, 1.1, 1.2));
  c.now = 1000;
  c.p.poll();
  c.p.takeDropped();
  c.p.addStep(step(2, 200, 1.0, 1.1));  // too late: 3 was taken without it
  const auto dropped = c.p.takeDropped();
  ASSERT_EQ(dropped.size(), 1u);
  EXPECT_EQ(dropped[0].step.id, 2u);
  EXPECT_NE(dropped[0].reason.find("after command 3"), std::string::npos) << dropped[0].reason;
}

TEST(CommandFramePairer, IdsStartingAgainAreNotWaitedFor) {
  ClockedPairer c;  // a restarted driver numbers its commands from 1 again
  c.p.addFrame(100, frame(1));
  c.p.addStep(step(7, 100, 0.0, 1.0));
  c.p.addFrame(200, frame(2));
  c.p.addStep(step(1, 200, 1.0, 1.1));
  EXPECT_EQ(c.p.pendingSteps(), 0u);
  ASSERT_EQ(c.p.takePairs().size(), 1u);
}

TEST(CommandFramePairer, EqualStampsAreTakenInIdOrderWithoutWaiting) {
  ClockedPairer c;
  c.p.addFrame(100, frame(1));
  c.p.addStep(step(1, 100, 0.0, 1.0));
  c.p.addFrame(200, frame(2));
  c.p.addStep(step(3, 200, 1.0, 1.0));  // a refused-like zero move stamped as step 2 (same image)
  c.p.addStep(step(2, 200, 1.0, 1.0));
  EXPECT_EQ(c.p.pendingSteps(), 0u);  // 2 was already here: nothing to wait for
  const auto pairs = c.p.takePairs();
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].step.id, 2u);
  EXPECT_EQ(pairs[1].step.id, 3u);
}

TEST(CommandFramePairer, ADuplicateOfTheLastStepIsDroppedNotPairedAgain) {
  ClockedPairer c;
  c.p.addFrame(100, frame(1));
  c.p.addStep(step(1, 100, 0.0, 1.0));
  c.p.addFrame(200, frame(2));
  c.p.addStep(step(2, 200, 1.0, 1.1));
  ASSERT_EQ(c.p.takePairs().size(), 1u);
  c.p.takeDropped();
  c.p.addStep(step(2, 200, 1.0, 1.1));
  EXPECT_TRUE(c.p.takePairs().empty());
  const auto dropped = c.p.takeDropped();
  ASSERT_EQ(dropped.size(), 1u);
  EXPECT_NE(dropped[0].reason.find("duplicate"), std::string::npos) << dropped[0].reason;
}

TEST(CommandFramePairer, StampsGoingBackWithAnUnrelatedIdStartANewChain) {
  ClockedPairer c;  // a recorded run played again into the same learners: time starts over
  c.p.addFrame(1000, frame(1));
  c.p.addStep(step(40, 1000, 0.0, 1.0));
  c.p.addFrame(1100, frame(2));
  c.p.addStep(step(41, 1100, 1.0, 1.1));
  ASSERT_EQ(c.p.takePairs().size(), 1u);
  c.p.addFrame(100, frame(3));
  c.p.addStep(step(1, 100, 0.0, 1.0));
  c.p.addFrame(200, frame(4));
  c.p.addStep(step(2, 200, 1.0, 1.1));
  const auto pairs = c.p.takePairs();
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].step.id, 2u);
  EXPECT_EQ(*pairs[0].before, 3);
  EXPECT_EQ(*pairs[0].after, 4);
}

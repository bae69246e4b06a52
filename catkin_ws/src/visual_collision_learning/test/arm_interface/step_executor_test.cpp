#include "visual_collision_learning/arm_interface/step_executor.h"

#include <gtest/gtest.h>

namespace arm = visual_collision_learning::arm_interface;

namespace {

struct Image {
  int number = 0;
};
using Executor = arm::StepExecutor<Image>;

arm::ArmInterfaceConfig twoJoints() {
  arm::ArmInterfaceConfig c;
  c.joint_names = {"joint1", "joint2"};
  c.q_min = {0.0, 0.8};
  c.q_max = {0.9, 2.6};
  c.settle_time = 0.5;
  c.timeout = 4.0;
  c.frame_timeout = 1.0;
  return c;
}

arm::ArmCommand relative(std::uint32_t id, double dq1, double dq2) {
  arm::ArmCommand c;
  c.id = id;
  c.mode = arm::ArmCommand::kRelative;
  c.q = {dq1, dq2};
  return c;
}

std::shared_ptr<const Image> image(int number) { return std::make_shared<Image>(Image{number}); }

}  // namespace

TEST(StepExecutor, AnswersWithTheFirstImageAfterTheMotionEnded) {
  Executor e(twoJoints());
  e.addJoints({0.4, 1.7}, 1000, 0.0);
  e.addFrame(900, image(1), 0.0);
  e.addCommand(relative(1, 0.1, 0.0), 0.0);
  auto targets = e.takeTargets();
  ASSERT_EQ(targets.size(), 1u);
  EXPECT_EQ(targets[0], (std::vector<double>{0.5, 1.7}));
  e.addJoints({0.45, 1.7}, 1100, 0.1);
  e.addFrame(1150, image(2), 0.15);  // taken while moving: before the motion ended, never the answer's
  e.addJoints({0.5, 1.7}, 1200, 0.2);   // reached, stamped 1200
  EXPECT_TRUE(e.takeAnswers().empty());  // no image at or after 1200 yet
  e.addFrame(1230, image(3), 0.25);
  auto answers = e.takeAnswers();
  ASSERT_EQ(answers.size(), 1u);
  EXPECT_EQ(answers[0].step.id, 1u);
  EXPECT_EQ(answers[0].stamp_ns, 1230);
  ASSERT_TRUE(answers[0].frame);
  EXPECT_EQ(answers[0].frame->number, 3);
  EXPECT_EQ(answers[0].step.reason, "");
}

TEST(StepExecutor, OneCommandAtATimeEachWithItsOwnImage) {
  Executor e(twoJoints());
  e.addJoints({0.4, 1.7}, 1000, 0.0);
  e.addCommand(relative(1, 0.0, 0.0), 0.0);  // a zero move: reached at the next reading
  e.addCommand(relative(2, 0.0, 0.1), 0.0);
  EXPECT_EQ(e.takeTargets().size(), 1u);  // the second waits for the first's image
  EXPECT_EQ(e.queued(), 1u);
  e.addJoints({0.4, 1.7}, 1010, 0.01);
  // An image that came before the second reading but is stamped after it (the camera is faster than the arm's driver).
  e.addFrame(1020, image(1), 0.02);
  auto targets = e.takeTargets();
  ASSERT_EQ(targets.size(), 1u);  // only now the second starts, relative to the reading: 1.7 + 0.1
  EXPECT_NEAR(targets[0][1], 1.8, 1e-12);
  // Reached at a reading stamped before the last image handed out: the next image is a new one.
  e.addJoints({0.4, 1.8}, 1015, 0.1);
  EXPECT_TRUE(e.takeAnswers().size() == 1u);  // the first's
  e.addFrame(1020, image(9), 0.1);             // the same stamp again: never handed out twice
  EXPECT_TRUE(e.takeAnswers().empty());
  e.addFrame(1040, image(2), 0.12);
  auto answers = e.takeAnswers();
  ASSERT_EQ(answers.size(), 1u);
  EXPECT_EQ(answers[0].step.id, 2u);
  EXPECT_EQ(answers[0].frame->number, 2);
  EXPECT_EQ(answers[0].stamp_ns, 1040);
}

TEST(StepExecutor, RefusedCommandAnsweredWithAnImageToo) {
  Executor e(twoJoints());
  e.addJoints({0.4, 1.7}, 1000, 0.0);
  arm::ArmCommand bad = relative(5, 0.1, 0.0);
  bad.q.push_back(0.2);
  e.addCommand(bad, 0.0);
  EXPECT_TRUE(e.takeTargets().empty());
  e.addFrame(1005, image(1), 0.01);
  auto answers = e.takeAnswers();
  ASSERT_EQ(answers.size(), 1u);
  EXPECT_FALSE(answers[0].step.accepted);
  EXPECT_EQ(answers[0].step.reason, "expected 2 joint values, got 3");
  EXPECT_EQ(answers[0].frame->number, 1);
}

TEST(StepExecutor, NoImageInTimeAnswersAloneAndSaysSo) {
  Executor e(twoJoints());
  e.addJoints({0.4, 1.7}, 1000, 0.0);
  e.addCommand(relative(1, 0.0, 0.0), 0.0);
  e.addJoints({0.4, 1.7}, 1100, 0.1);  // reached
  e.tick(1.05);
  EXPECT_TRUE(e.takeAnswers().empty());
  e.tick(1.1);
  auto answers = e.takeAnswers();
  ASSERT_EQ(answers.size(), 1u);
  EXPECT_FALSE(answers[0].frame);
  EXPECT_EQ(answers[0].stamp_ns, 1100);
  EXPECT_EQ(answers[0].step.reason, "no camera image within 1.00 s after the motion ended");
}

TEST(StepExecutor, TimedOutMotionAnsweredThroughTick) {
  Executor e(twoJoints());
  e.addJoints({0.4, 1.7}, 1000, 0.0);
  e.addCommand(relative(1, 0.3, 0.0), 0.0);
  for (int k = 1; k < 40; ++k) e.addJoints({0.4 + 0.003 * k, 1.7}, 1000 + k, 0.1 * k);  // creeping
  e.tick(3.99);
  e.addFrame(2000, image(1), 3.99);
  EXPECT_TRUE(e.takeAnswers().empty());
  e.tick(4.0);
  auto answers = e.takeAnswers();
  ASSERT_EQ(answers.size(), 1u);
  EXPECT_TRUE(answers[0].step.accepted);
  EXPECT_EQ(answers[0].step.reason.rfind("timed out after 4.00 s", 0), 0u) << answers[0].step.reason;
  EXPECT_EQ(answers[0].frame->number, 1);
}

TEST(StepExecutor, NoJointReadingsRefusesAfterTheTimeout) {
  Executor e(twoJoints());
  e.addCommand(relative(1, 0.0, 0.0), 0.0);
  e.tick(3.9);
  e.addFrame(10, image(1), 3.9);
  EXPECT_TRUE(e.takeAnswers().empty());
  e.tick(4.0);
  auto answers = e.takeAnswers();
  ASSERT_EQ(answers.size(), 1u);
  EXPECT_FALSE(answers[0].step.accepted);
  EXPECT_EQ(answers[0].step.q_before.size(), 2u);
  EXPECT_NE(answers[0].step.reason.find("no joint readings"), std::string::npos);
  EXPECT_TRUE(e.takeTargets().empty());
}

TEST(StepExecutor, QAfterIsTheReadingWhenTheImageIsChosenSoTheNextCommandStartsThere) {
  Executor e(twoJoints());
  e.addJoints({0.4, 1.7}, 1000, 0.0);
  e.addCommand(relative(1, 0.1, 0.0), 0.0);
  ASSERT_EQ(e.takeTargets().size(), 1u);
  e.addJoints({0.498, 1.7}, 1200, 0.2);  // within position_tolerance: reached, 2 mrad short
  e.addJoints({0.4995, 1.7001}, 1210, 0.21);  // still creeping (and the encoders' noise) before the image
  e.addFrame(1230, image(3), 0.25);
  auto answers = e.takeAnswers();
  ASSERT_EQ(answers.size(), 1u);
  EXPECT_EQ(answers[0].step.q_after, (std::vector<double>{0.4995, 1.7001}));  // as the image shows it
  e.addCommand(relative(2, 0.0, 0.1), 0.3);
  auto targets = e.takeTargets();
  ASSERT_EQ(targets.size(), 1u);
  EXPECT_NEAR(targets[0][1], 1.8001, 1e-12);  // from the same reading
}

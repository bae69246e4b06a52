#include "../../src/nodelets/feature_conversions.h"
#include "../../src/nodelets/input_checks.h"

#include <gtest/gtest.h>
#include <sensor_msgs/image_encodings.h>

#include <cmath>
#include <limits>
#include <string>

namespace vcl = visual_collision_learning;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// "" passes; otherwise the problem must contain `expected`.
void expectProblem(const std::string& problem, const std::string& expected) {
  if (expected.empty()) {
    EXPECT_EQ(problem, "");
  } else {
    EXPECT_NE(problem.find(expected), std::string::npos) << "problem: \"" << problem << "\", expected: " << expected;
  }
}

vcl::StepResult goodStep() {
  vcl::StepResult s;
  s.id = 7;
  s.accepted = true;
  s.q_before = {0.1, 1.2};
  s.q_after = {0.15, 1.2};
  s.dq_commanded = {0.05, 0.0};
  return s;
}

sensor_msgs::Image image(std::uint32_t w, std::uint32_t h, const std::string& encoding, std::uint32_t channels) {
  sensor_msgs::Image m;
  m.width = w;
  m.height = h;
  m.encoding = encoding;
  m.step = w * channels;
  m.data.resize(static_cast<std::size_t>(m.step) * h);
  return m;
}

sensor_msgs::CameraInfo info(std::uint32_t w, std::uint32_t h) {
  sensor_msgs::CameraInfo c;
  c.width = w;
  c.height = h;
  c.K = {500, 0, w / 2.0, 0, 500, h / 2.0, 0, 0, 1};
  return c;
}

}  // namespace

TEST(InputChecks, JointCountProblemAsksForTwoValuesInEveryJointArrayEvenOfARefusedStep) {
  expectProblem(vcl::jointCountProblem(goodStep()), "");
  vcl::StepResult s = goodStep();
  s.accepted = false;
  s.dq_commanded.clear();
  expectProblem(vcl::jointCountProblem(s), "command 7: 2 + 2 + 0 values in q_before + q_after + dq_commanded, expected 2 each");
  s = goodStep();
  s.q_before.push_back(0.0);
  expectProblem(vcl::jointCountProblem(s), "3 + 2 + 2 values");
}

TEST(InputChecks, StepResultNonFiniteJointsOrAnAcceptedStepWithoutTwoJointsAreRefusedNamingTheCommand) {
  expectProblem(vcl::problemOf(goodStep()), "");
  vcl::StepResult s = goodStep();
  s.q_after[1] = kNaN;
  expectProblem(vcl::problemOf(s), "command 7: q_after[1] is nan");
  s = goodStep();
  s.q_before[0] = -kInf;
  expectProblem(vcl::problemOf(s), "q_before[0] is -inf");
  s = goodStep();
  s.dq_commanded[0] = kNaN;
  expectProblem(vcl::problemOf(s), "dq_commanded[0] is nan");
  s = goodStep();
  s.q_after = {0.1};
  expectProblem(vcl::problemOf(s), "accepted with 2 + 1 joint readings");
  s.accepted = false;  // a refused command may carry anything finite: nothing moved
  expectProblem(vcl::problemOf(s), "");
  s.dq_commanded.clear();  // a real arm may not report it
  expectProblem(vcl::problemOf(s), "");
  s = goodStep();
  s.accepted = false;  // refused for want of joint readings (the real arm's adapter): unknown, passed on
  s.q_before = s.q_after = s.dq_commanded = {kNaN, kNaN};
  expectProblem(vcl::problemOf(s), "");
}

TEST(InputChecks, MotorCommandNonFiniteOrUnknownModeIsRefused) {
  vcl::MotorCommand c;
  c.id = 3;
  c.mode = vcl::MotorCommand::RELATIVE;
  c.q = {0.05, 0.0};
  expectProblem(vcl::problemOf(c), "");
  c.q[1] = kNaN;
  expectProblem(vcl::problemOf(c), "command 3: q[1] is nan");
  c.q[1] = 0.0;
  c.mode = 9;
  expectProblem(vcl::problemOf(c), "unknown mode 9");
}

TEST(InputChecks, AFoundBodyWithNonFiniteNumbersIsRefusedANotFoundOneIsNotRead) {
  vcl::BodyObservation b;
  b.id = 11;
  b.found = true;
  b.position.x = 10;
  b.position.y = 20;
  expectProblem(vcl::problemOf(b), "");
  b.position.y = kNaN;
  expectProblem(vcl::problemOf(b), "command 11: position.y is nan");
  b.position.y = 20;
  b.displacement.x = kInf;
  expectProblem(vcl::problemOf(b), "displacement.x is inf");
  b.displacement.x = 0;
  b.confidence = kNaN;
  expectProblem(vcl::problemOf(b), "confidence");
  b.found = false;
  expectProblem(vcl::problemOf(b), "");
}

TEST(InputChecks, JointStatesAndCameraInfoAndReachGoals) {
  sensor_msgs::JointState j;
  j.name = {"joint1", "joint2"};
  j.position = {0.1, 0.2};
  expectProblem(vcl::problemOf(j), "");
  j.position[0] = kNaN;
  expectProblem(vcl::problemOf(j), "position[0] is nan");
  j.position = {0.1};
  expectProblem(vcl::problemOf(j), "2 names for 1 positions");
  j.position = {0.1, 0.2};
  j.velocity = {0.0, kInf};
  expectProblem(vcl::problemOf(j), "velocity[1] is inf");

  expectProblem(vcl::problemOf(info(640, 480)), "");
  expectProblem(vcl::problemOf(info(0, 480)), "size 0x480 is empty");
  sensor_msgs::CameraInfo c = info(640, 480);
  c.K[4] = kNaN;
  expectProblem(vcl::problemOf(c), "focal lengths");

  vcl::ReachGoal g;
  g.target.x = 100;
  g.target.y = 200;
  expectProblem(vcl::problemOf(g), "");
  g.target.y = kNaN;
  expectProblem(vcl::problemOf(g), "is not a finite pixel");
}

TEST(InputChecks, ImagesEmptyOfAnotherEncodingShortOrOfAnotherSizeThanTheCameraInfoAreRefused) {
  namespace enc = sensor_msgs::image_encodings;
  const sensor_msgs::CameraInfo cam = info(64, 48);
  expectProblem(vcl::imageProblem(image(64, 48, enc::RGB8, 3), &cam), "");
  expectProblem(vcl::imageProblem(image(64, 48, enc::MONO8, 1), &cam), "");
  expectProblem(vcl::imageProblem(image(64, 48, enc::BGR8, 3), nullptr), "");
  expectProblem(vcl::imageProblem(image(0, 0, enc::RGB8, 3), &cam), "empty image (0x0)");
  expectProblem(vcl::imageProblem(image(64, 48, enc::TYPE_32FC1, 4), &cam), "encoding '32FC1' is not rgb8, bgr8 or mono8");
  expectProblem(vcl::imageProblem(image(64, 48, "yuv_weird", 2), &cam), "unknown encoding 'yuv_weird'");
  expectProblem(vcl::imageProblem(image(32, 48, enc::RGB8, 3), &cam), "size 32x48 differs from the camera_info's 64x48");
  // A camera_info that is itself unusable says nothing about the size.
  const sensor_msgs::CameraInfo empty_info = info(0, 0);
  expectProblem(vcl::imageProblem(image(32, 48, enc::RGB8, 3), &empty_info), "");

  sensor_msgs::Image short_data = image(64, 48, enc::RGB8, 3);
  short_data.data.resize(100);  // cv_bridge would read past it
  expectProblem(vcl::imageProblem(short_data, nullptr), "100 data bytes, step x height = 9216");
  sensor_msgs::Image narrow_step = image(64, 48, enc::RGB8, 3);
  narrow_step.step = 100;
  narrow_step.data.resize(100 * 48);
  expectProblem(vcl::imageProblem(narrow_step, nullptr), "step 100 is less than a row of 64 rgb8 pixels (192 bytes)");
  // The layout check alone (the evaluator's depth and label images) takes any known encoding.
  expectProblem(vcl::problemOf(image(64, 48, enc::TYPE_32FC1, 4)), "");
  expectProblem(vcl::problemOf(short_data), "100 data bytes");
}

TEST(InputChecks, ProblemIfAnyChecksTheTypesItKnowsAndPassesTheOthers) {
  vcl::StepResult s = goodStep();
  s.q_after[0] = kNaN;
  expectProblem(vcl::problemIfAny(s), "q_after[0] is nan");
  vcl::FeatureMatches unchecked;
  expectProblem(vcl::problemIfAny(unchecked), "");
}

TEST(InputChecks, AFeatureFrameWithNonFiniteValuesIsRefusedByItsConversion) {
  vcl::vision::FeatureSet set;
  set.keypoints = {{1.5f, 2.5f, 3.0f, 45.0f, 0.02f, 1}};
  set.descriptors = cv::Mat::zeros(1, 128, CV_32F);
  vcl::FeatureFrame msg;
  vcl::toMessage(set, msg);
  EXPECT_NO_THROW(vcl::fromMessage(msg));
  vcl::FeatureFrame bad_keypoint = msg;
  bad_keypoint.keypoints[0].y = std::numeric_limits<float>::quiet_NaN();
  try {
    vcl::fromMessage(bad_keypoint);
    ADD_FAILURE() << "converted";
  } catch (const std::invalid_argument& e) {
    expectProblem(e.what(), "keypoint 0 holds a non-finite value");
  }
  vcl::FeatureFrame bad_descriptor = msg;
  bad_descriptor.descriptors[130 - 128 + 5] = std::numeric_limits<float>::infinity();
  try {
    vcl::fromMessage(bad_descriptor);
    ADD_FAILURE() << "converted";
  } catch (const std::invalid_argument& e) {
    expectProblem(e.what(), "descriptor value 7 (keypoint 0) is not finite");
  }
}

// The Simulator nodelet's message conversions: what arm/step carries, camera info, ground truth.
#include "../../src/nodelets/sim_conversions.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vcl = visual_collision_learning;

TEST(SimConversions, AnUnknownModeIsRefusedAndNothingMoves) {
  vcl::sim::Simulator simulator{vcl::sim::SceneConfig()};
  const vcl::sim::JointVector start = simulator.q();
  vcl::MotorCommand cmd;
  cmd.mode = 7;
  cmd.q = {0.1, 0.1};
  const vcl::sim::StepOutcome out = vcl::stepFromMessage(simulator, cmd);
  EXPECT_FALSE(out.accepted);
  EXPECT_EQ(out.reason, "unknown mode 7 (0 RELATIVE, 1 ABSOLUTE)");
  EXPECT_EQ(simulator.q(), start);
  EXPECT_EQ(out.q_after, start);
}

TEST(SimConversions, StepResultCarriesJointReadingsAndClampingButNoContact) {
  vcl::sim::StepOutcome out;
  out.accepted = true;
  out.clamped = true;
  out.reason = "target clamped";
  out.blocked = true;
  out.contact_note = "blocked: link2 would hit box";
  out.q_before = vcl::sim::JointVector(0.1, 1.0);
  out.q_after = vcl::sim::JointVector(0.1, 1.0);
  out.dq_commanded = vcl::sim::JointVector(0.0, 0.2);
  std_msgs::Header header;
  header.stamp = ros::Time(12, 34);
  header.frame_id = "stereo_left_optical";
  const vcl::StepResultPtr r = vcl::toStepResult(9, header, out);
  EXPECT_EQ(r->id, 9u);
  EXPECT_EQ(r->header.stamp, ros::Time(12, 34));
  EXPECT_TRUE(r->accepted);
  EXPECT_TRUE(r->clamped);
  EXPECT_EQ(r->reason, "target clamped");
  EXPECT_EQ(r->q_before, (std::vector<double>{0.1, 1.0}));
  EXPECT_EQ(r->q_after, (std::vector<double>{0.1, 1.0}));
  EXPECT_EQ(r->dq_commanded, (std::vector<double>{0.0, 0.2}));
}

TEST(SimConversions, RightCameraInfoCarriesTheBaselineTheRosWay) {
  vcl::sim::SceneConfig scene;  // fx 600, baseline 0.10
  const vcl::sim::StereoRig rig = vcl::sim::makeStereoRig(scene.camera);
  std_msgs::Header header;
  const auto left = vcl::toCameraInfo(rig, header, false), right = vcl::toCameraInfo(rig, header, true);
  EXPECT_EQ(left->P[3], 0.0);
  EXPECT_DOUBLE_EQ(right->P[3], -600.0 * 0.10);
  EXPECT_EQ(right->K[0], 600.0);
  EXPECT_EQ(right->K[2], 319.5);
}

TEST(SimConversions, GroundTruthNamesEachObstacleWithItsDistanceToTheArm) {
  vcl::sim::Simulator simulator{vcl::sim::SceneConfig()};  // q_start (25, 100) deg
  vcl::sim::Box far;
  far.name = "far_box";
  far.pose = Eigen::Translation3d(-0.3, -0.2, 0.04) * Eigen::Quaterniond::Identity();
  far.size = Eigen::Vector3d(0.05, 0.05, 0.2);
  std::string message;
  ASSERT_TRUE(simulator.setObstacles({far}, &message)) << message;
  std_msgs::Header header;
  const vcl::GroundTruthStatePtr gt = vcl::toGroundTruth(simulator, header, 3, nullptr);
  ASSERT_EQ(gt->obstacle_names, std::vector<std::string>{"far_box"});
  ASSERT_EQ(gt->obstacle_distances.size(), 1u);
  // Joint 1 is at the origin, the base 9 cm wide; the box's nearest corner is ~0.3 m from the arm.
  EXPECT_GT(gt->obstacle_distances[0], 0.2);
  EXPECT_LT(gt->obstacle_distances[0], 0.5);
  EXPECT_FALSE(gt->blocked);
  EXPECT_EQ(gt->id, 3u);
}

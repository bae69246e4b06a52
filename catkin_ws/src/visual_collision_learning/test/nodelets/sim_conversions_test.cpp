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

TEST(SimConversions, ArmTransformsChainFromTheWorldToTheToolAndJointStatesNameBothJoints) {
  vcl::sim::Simulator simulator{vcl::sim::SceneConfig()};
  const vcl::sim::ArmPoses poses = simulator.poses();
  const ros::Time stamp(12, 5);
  const auto t = vcl::armTransforms(poses, "world", stamp);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].header.frame_id, "world");
  EXPECT_EQ(t[0].child_frame_id, "link1");
  EXPECT_EQ(t[1].header.frame_id, "link1");
  EXPECT_EQ(t[1].child_frame_id, "link2");
  EXPECT_EQ(t[2].header.frame_id, "link2");
  EXPECT_EQ(t[2].child_frame_id, "tool");
  // The chain's translations, each rotated by its parent's, add up to the tool's position.
  const Eigen::Vector3d link2_in_world = poses.link1 * Eigen::Vector3d(t[1].transform.translation.x,
                                                                        t[1].transform.translation.y,
                                                                        t[1].transform.translation.z);
  const Eigen::Vector3d tool_in_world = poses.link2 * Eigen::Vector3d(t[2].transform.translation.x,
                                                                       t[2].transform.translation.y,
                                                                       t[2].transform.translation.z);
  EXPECT_LT((link2_in_world - poses.link2.translation()).norm(), 1e-9);
  EXPECT_LT((tool_in_world - poses.tool.translation()).norm(), 1e-9);
  for (const auto& x : t) EXPECT_EQ(x.header.stamp, stamp);

  const sensor_msgs::JointStatePtr joints = vcl::toJointState(vcl::sim::JointVector(0.25, 1.5), stamp);
  EXPECT_EQ(joints->name, (std::vector<std::string>{"joint1", "joint2"}));
  EXPECT_EQ(joints->position, (std::vector<double>{0.25, 1.5}));
  EXPECT_EQ(joints->header.stamp, stamp);
}

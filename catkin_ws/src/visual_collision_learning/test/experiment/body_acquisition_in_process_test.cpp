// body_acquisition end to end in one process, no ROS master: sim::Simulator as the arm, SIFT and the body
// detector of the vision core as perception. The expectations are checked against the simulator's own
// ground truth (labels, depth, kinematics), which only a test or the evaluator may read.
#include "sim_ports.h"

#include "visual_collision_learning/experiment/phases/body_acquisition_phase.h"

#include <gtest/gtest.h>

namespace ex = visual_collision_learning::experiment;
namespace sim = visual_collision_learning::sim;
namespace vision = visual_collision_learning::vision;

using namespace visual_collision_learning::experiment::testing;  // SimArm, VisionPerception, SimScene

TEST(BodyAcquisitionInProcess, FindsTheBodyOnTheArmAtEveryProbeWithoutAMaster) {
  sim::SceneConfig scene;  // the default scene: the paper's arm and joint range, obstacle-free
  sim::Simulator simulator(scene);
  SimArm arm(simulator);
  VisionPerception perception(arm);
  SimScene scene_port(simulator);
  ex::testing::RecordingProgress progress;
  ex::PhaseContext context{arm, perception, &scene_port, progress, 1};
  const int poses = 4;
  ex::BodyAcquisitionPhase(ex::BodyAcquisitionPhase::Config{poses, 0.0349, 0.0873, 1.0}).run(context);

  EXPECT_EQ(scene_port.clears, 1);
  ASSERT_EQ(perception.results.size(), static_cast<std::size_t>(poses));
  const sim::ArmKinematics kinematics(scene.arm);
  const sim::PinholeCamera& camera = simulator.rig().left;
  for (const auto& [id, body] : perception.results) {
    ASSERT_TRUE(body.found) << "command " << id << ": " << body.reason;
    EXPECT_GE(body.member_indices.size(), 5u);
    // On the arm: the label under the body position after the command is link 1 or link 2.
    const Frame& after = arm.frames.at(id);
    const Frame& before = arm.frames.at(id - 1);
    const int u = static_cast<int>(std::lround(body.position.x)), v = static_cast<int>(std::lround(body.position.y));
    const int link = after.labels.at<std::uint8_t>(v, u);
    ASSERT_TRUE(link == 1 || link == 2) << "command " << id << ": body at (" << u << ", " << v << ") on label " << link;
    // And it moved as the arm did: the surface point under the body before the command, carried by the true
    // link motion, lands within 3 px of where the body detector says it went.
    const cv::Point2d from = body.position - body.mean_displacement_px;
    const int ub = static_cast<int>(std::lround(from.x)), vb = static_cast<int>(std::lround(from.y));
    const float z = before.depth.at<float>(vb, ub);
    ASSERT_TRUE(std::isfinite(z)) << "command " << id;
    const sim::ArmPoses pb = kinematics.poses(before.q), pa = kinematics.poses(after.q);
    const Eigen::Isometry3d& link_before = before.labels.at<std::uint8_t>(vb, ub) == 1 ? pb.link1 : pb.link2;
    const Eigen::Isometry3d& link_after = before.labels.at<std::uint8_t>(vb, ub) == 1 ? pa.link1 : pa.link2;
    const Eigen::Vector3d moved = camera.project(link_after * link_before.inverse() * camera.backProject(from.x, from.y, z));
    EXPECT_LT((Eigen::Vector2d(moved.x(), moved.y()) - Eigen::Vector2d(body.position.x, body.position.y)).norm(), 3.0)
        << "command " << id;
  }
  // Every probe reported, with its id, then the phase's end.
  ASSERT_EQ(progress.reports.size(), static_cast<std::size_t>(poses + 2));
  EXPECT_EQ(progress.reports[1].probe_id, 2u);
  EXPECT_EQ(progress.reports[poses].probe_id, static_cast<std::uint32_t>(2 * poses));
  EXPECT_TRUE(progress.reports.back().phase_done);
}

// Body tracking end to end in one process, no ROS master: body acquisition on sim::Simulator gives the training
// frames, vision::BodyModelLearner the model, and the model finds its part in single frames of postures it never
// saw. Checked against the simulator's labels, depth and kinematics (only a test or the evaluator reads them).
#include "sim_ports.h"

#include "visual_collision_learning/experiment/body_acquisition_plan.h"
#include "visual_collision_learning/experiment/phases/body_acquisition_phase.h"
#include "visual_collision_learning/vision/body_model_learner.h"

#include <gtest/gtest.h>

#include <random>

namespace ex = visual_collision_learning::experiment;
namespace sim = visual_collision_learning::sim;
namespace vision = visual_collision_learning::vision;

using namespace visual_collision_learning::experiment::testing;  // SimArm, VisionPerception, SimScene

namespace {

/// The material point under pixel `at` of `frame` in its link's frame, and the link (0 when off the arm).
std::pair<int, Eigen::Vector3d> materialPoint(const Frame& frame, const cv::Point2d& at, const sim::ArmKinematics& kinematics,
                                              const sim::PinholeCamera& camera) {
  const int u = static_cast<int>(std::lround(at.x)), v = static_cast<int>(std::lround(at.y));
  if (u < 0 || v < 0 || u >= frame.labels.cols || v >= frame.labels.rows) return {0, Eigen::Vector3d::Zero()};
  const int link = frame.labels.at<std::uint8_t>(v, u);
  const float z = frame.depth.at<float>(v, u);
  if ((link != 1 && link != 2) || !std::isfinite(z)) return {0, Eigen::Vector3d::Zero()};
  const sim::ArmPoses poses = kinematics.poses(frame.q);
  const Eigen::Isometry3d& pose = link == 1 ? poses.link1 : poses.link2;
  return {link, pose.inverse() * camera.backProject(at.x, at.y, z)};
}

class BodyTrackingInProcess : public ::testing::Test {
 protected:
  void SetUp() override {
    SimScene scene_port(simulator);
    ex::testing::RecordingProgress progress;
    ex::PhaseContext context{arm, perception, &scene_port, progress, 1};
    ex::BodyAcquisitionPhase(ex::BodyAcquisitionPhase::Config{kPoses, 0.0349, 0.0873, 1.0}).run(context);
    vision::BodyModelLearner learner;
    for (const auto& [id, body] : perception.results) {
      if (body.found) learner.add(arm.frames.at(id).features, body.member_indices);
    }
    model = learner.build(&report);
  }

  static constexpr int kPoses = 30;
  sim::SceneConfig scene;  // the default scene
  sim::Simulator simulator{scene};
  SimArm arm{simulator};
  VisionPerception perception{arm};
  vision::BodyModel model;
  vision::BodyModelReport report;
};

TEST_F(BodyTrackingInProcess, FindsOnePartOfTheArmInSingleFramesOfNewPostures) {
  EXPECT_GE(report.aligned, kPoses / 2) << report.aligned << " of " << report.usable << " training frames on the part";
  EXPECT_GE(model.size(), 20u);
  const sim::ArmKinematics kinematics(scene.arm);
  const sim::PinholeCamera& camera = simulator.rig().left;
  ex::BodyAcquisitionParams fresh;
  fresh.q_min = {scene.arm.q_min[0], scene.arm.q_min[1]};
  fresh.q_max = {scene.arm.q_max[0], scene.arm.q_max[1]};
  fresh.poses = 12;
  fresh.seed = 99;  // postures body acquisition never visited
  std::map<int, std::vector<Eigen::Vector3d>> by_link;
  std::mt19937 rng(7);
  for (const ex::BodyProbe& probe : ex::makeBodyAcquisitionPlan(fresh)) {
    const ex::ArmStep step = arm.move(probe.posture, ex::ArmPort::Mode::kAbsolute);
    const Frame& frame = arm.frames.at(step.id);
    const vision::BodyLocalization at = model.localize(frame.features);
    ASSERT_TRUE(at.found) << "posture (" << probe.posture.transpose() << "): " << at.reason;
    EXPECT_GT(at.confidence, 0.3);
    const auto [link, point] = materialPoint(frame, at.position, kinematics, camera);
    ASSERT_NE(link, 0) << "posture (" << probe.posture.transpose() << "): reference point off the arm";
    by_link[link].push_back(point);
    // Robust to losing features: half of the frame's keypoints dropped at random, the point stays put.
    vision::FeatureSet half;
    std::vector<int> rows;
    for (std::size_t i = 0; i < frame.features.size(); ++i) {
      if (rng() % 2 == 0) rows.push_back(static_cast<int>(i));
    }
    half.descriptors = cv::Mat(static_cast<int>(rows.size()), vision::kDescriptorSize, CV_32F);
    for (std::size_t k = 0; k < rows.size(); ++k) {
      half.keypoints.push_back(frame.features.keypoints[static_cast<std::size_t>(rows[k])]);
      frame.features.descriptors.row(rows[k]).copyTo(half.descriptors.row(static_cast<int>(k)));
    }
    const vision::BodyLocalization partial = model.localize(half);
    ASSERT_TRUE(partial.found) << partial.reason;
    EXPECT_LT(cv::norm(partial.position - at.position), 3.0);
  }
  // One link, one material point: the spread of its place on the link is that of a fixed point (target 15 mm).
  ASSERT_EQ(by_link.size(), 1u) << "the reference point moved between links";
  const std::vector<Eigen::Vector3d>& points = by_link.begin()->second;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  double sum2 = 0;
  for (const auto& p : points) sum2 += (p - mean).squaredNorm();
  const double spread = std::sqrt(sum2 / static_cast<double>(points.size()));
  RecordProperty("spread_mm", std::to_string(spread * 1000));
  RecordProperty("model", std::to_string(model.size()) + " features, " + std::to_string(report.aligned) + " of " +
                              std::to_string(report.usable) + " frames aligned, link " + std::to_string(by_link.begin()->first));
  EXPECT_LT(spread, 0.015);
}

}  // namespace

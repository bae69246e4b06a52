// body_acquisition end to end in one process, no ROS master: sim::Simulator as the arm, SIFT and the body
// detector of the vision core as perception. The expectations are checked against the simulator's own
// ground truth (labels, depth, kinematics), which only a test or the evaluator may read.
#include "fake_ports.h"

#include "visual_collision_learning/experiment/phases/body_acquisition_phase.h"
#include "visual_collision_learning/sim/simulator.h"
#include "visual_collision_learning/vision/body_detector.h"
#include "visual_collision_learning/vision/sift_extractor.h"

#include <gtest/gtest.h>

#include <map>

namespace ex = visual_collision_learning::experiment;
namespace sim = visual_collision_learning::sim;
namespace vision = visual_collision_learning::vision;

namespace {

/// After every command: render, SIFT, and keep what the test needs to check the body.
struct Frame {
  vision::FeatureSet features;
  cv::Mat labels, depth;
  sim::JointVector q;
};

class SimArm : public ex::ArmPort {
 public:
  explicit SimArm(sim::Simulator& simulator) : sim_(simulator) { capture(0); }
  ex::ArmStep move(const Eigen::Vector2d& q, Mode mode) override {
    sim::Command c;
    c.mode = mode == Mode::kRelative ? sim::Command::Mode::kRelative : sim::Command::Mode::kAbsolute;
    c.q = {q[0], q[1]};
    const sim::StepOutcome out = sim_.step(c);
    ex::ArmStep step;
    step.id = ++last_id_;
    step.accepted = out.accepted;
    step.clamped = out.clamped;
    step.reason = out.reason;
    step.q_before = out.q_before;
    step.q_after = out.q_after;
    step.dq_commanded = out.dq_commanded;
    capture(step.id);
    return step;
  }
  ex::JointLimits jointLimits() const override {
    const sim::ArmConfig& arm = sim_.config().arm;
    return {Eigen::Vector2d(arm.q_min[0], arm.q_min[1]), Eigen::Vector2d(arm.q_max[0], arm.q_max[1])};
  }
  std::map<std::uint32_t, Frame> frames;  // by the id of the command that led to it (0: the start)

 private:
  void capture(std::uint32_t id) {
    sim::StereoFrame f;
    sim_.render(f);
    frames[id] = {sift_.extract(f.left_rgb), f.labels.clone(), f.depth.clone(), sim_.q()};
  }
  sim::Simulator& sim_;
  vision::SiftExtractor sift_;
  std::uint32_t last_id_ = 0;
};

/// The body of command `id` from the frames before and after it, as the BodyDetector nodelet pairs them.
class VisionPerception : public ex::PerceptionPort {
 public:
  explicit VisionPerception(const SimArm& arm) : arm_(arm) {}
  std::optional<ex::BodySighting> body(std::uint32_t id, double /*timeout_s*/) override {
    const vision::BodyResult r = detector_.detect(arm_.frames.at(id - 1).features, arm_.frames.at(id).features);
    results[id] = r;
    ex::BodySighting b;
    b.id = id;
    b.found = r.found;
    b.position = Eigen::Vector2d(r.position.x, r.position.y);
    b.reason = r.reason;
    return b;
  }
  visual_collision_learning::jacobian::JacobianGridSpec jacobianGrid(double) override {
    throw ex::PortError("body_acquisition needs no grid");
  }
  std::optional<ex::CollisionSighting> collision(std::uint32_t, double) override {
    throw ex::PortError("body_acquisition needs no collision learner");
  }
  void setCollisionLearning(bool) override { throw ex::PortError("body_acquisition needs no collision learner"); }
  std::map<std::uint32_t, vision::BodyResult> results;

 private:
  const SimArm& arm_;
  vision::BodyDetector detector_;
};

class SimScene : public ex::ScenePort {
 public:
  explicit SimScene(sim::Simulator& s) : sim_(s) {}
  const sim::SceneConfig& description() const override { return sim_.config(); }
  void setObstacles(const std::vector<ex::ObstaclePlacement>& obstacles) override {
    ASSERT_TRUE(obstacles.empty());  // body acquisition only ever clears
    std::string message;
    if (!sim_.setObstacles({}, &message)) throw ex::PortError(message);
    ++clears;
  }
  int clears = 0;

 private:
  sim::Simulator& sim_;
};

}  // namespace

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

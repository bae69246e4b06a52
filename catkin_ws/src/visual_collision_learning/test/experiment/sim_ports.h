#pragma once

// The ports over sim::Simulator and the vision core in one process, no ROS master: for the in-process tests.
// The frames keep the simulator's ground truth (labels, depth, posture), which only a test may read.
#include "fake_ports.h"

#include "visual_collision_learning/sim/simulator.h"
#include "visual_collision_learning/vision/body_detector.h"
#include "visual_collision_learning/vision/sift_extractor.h"

#include <gtest/gtest.h>

#include <map>

namespace visual_collision_learning {
namespace experiment {
namespace testing {

namespace ex = visual_collision_learning::experiment;
namespace sim = visual_collision_learning::sim;
namespace vision = visual_collision_learning::vision;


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
  std::optional<ex::BodySighting> trackedBody(std::uint32_t, double) override {
    throw ex::PortError("body_acquisition follows the motion cluster");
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


}  // namespace testing
}  // namespace experiment
}  // namespace visual_collision_learning

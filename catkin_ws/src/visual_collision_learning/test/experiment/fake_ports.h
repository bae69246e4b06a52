#pragma once

// Ports that record what a phase asks and answer like an ideal arm, for the phase unit tests.

#include "visual_collision_learning/experiment/ports.h"

#include <string>
#include <vector>

namespace visual_collision_learning {
namespace experiment {
namespace testing {

struct SentCommand {
  Eigen::Vector2d q;
  ArmPort::Mode mode;
};

/// Moves exactly as commanded (no limits, no obstacles) and records every command.
class FakeArm : public ArmPort {
 public:
  explicit FakeArm(JointLimits limits) : limits_(limits) {}
  ArmStep move(const Eigen::Vector2d& q, Mode mode) override {
    sent.push_back({q, mode});
    ArmStep step;
    step.id = static_cast<std::uint32_t>(sent.size());
    step.accepted = true;
    step.q_before = q_;
    const Eigen::Vector2d target = mode == Mode::kAbsolute ? q : Eigen::Vector2d(q_ + q);
    step.dq_commanded = target - q_;
    q_ = target;
    if (q_[1] > q2_wall) q_[1] = q2_wall;  // an obstacle stops joint 2 (stop at contact)
    step.q_after = q_;
    steps.push_back(step);
    return step;
  }
  JointLimits jointLimits() const override { return limits_; }
  std::vector<SentCommand> sent;
  std::vector<ArmStep> steps;
  double q2_wall = 1e9;  ///< [rad] joint 2 stops here, as at an obstacle

 private:
  JointLimits limits_;
  Eigen::Vector2d q_ = Eigen::Vector2d::Zero();
};

/// Finds a body for every command except those listed in `missing`; announces `grid`.
class FakePerception : public PerceptionPort {
 public:
  std::optional<BodySighting> body(std::uint32_t id, double /*timeout_s*/) override {
    asked.push_back(id);
    for (std::uint32_t m : missing) {
      if (m == id) return std::nullopt;
    }
    BodySighting b;
    b.id = id;
    b.found = true;
    return b;
  }
  /// The same answers as body(), in the same `asked` list.
  std::optional<BodySighting> trackedBody(std::uint32_t id, double timeout_s) override { return body(id, timeout_s); }
  jacobian::JacobianGridSpec jacobianGrid(double timeout_s) override {
    if (!has_grid) throw PortError("no jacobian_grid within " + std::to_string(timeout_s) + " s");
    return grid;
  }
  std::optional<CollisionSighting> collision(std::uint32_t id, double /*timeout_s*/) override {
    collisions_asked.push_back(id);
    CollisionSighting c;
    c.id = id;
    return c;
  }
  void setCollisionLearning(bool enabled) override { learning.push_back(enabled); }
  std::vector<std::uint32_t> asked, missing, collisions_asked;
  std::vector<bool> learning;
  bool has_grid = true;
  jacobian::JacobianGridSpec grid;
};

class FakeScene : public ScenePort {
 public:
  const sim::SceneConfig& description() const override { return scene; }
  sim::SceneConfig scene;
  void setObstacles(const std::vector<ObstaclePlacement>& obstacles) override { calls.push_back(obstacles); }
  std::vector<std::vector<ObstaclePlacement>> calls;
};

class RecordingProgress : public ProgressPort {
 public:
  void report(const Progress& p) override { reports.push_back(p); }
  void info(const std::string& line) override { lines.push_back(line); }
  void warn(const std::string& line) override { warnings.push_back(line); }
  std::vector<Progress> reports;
  std::vector<std::string> lines, warnings;
};

}  // namespace testing
}  // namespace experiment
}  // namespace visual_collision_learning

#pragma once

// Ports that record what a phase asks and answer like an ideal arm, for the phase unit tests.

#include "visual_collision_learning/experiment/ports.h"
#include "visual_collision_learning/jacobian/jacobian_grid_spec.h"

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
    if (arm) sent_when_asked.push_back(arm->sent.size());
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
    if (arm) sent_when_asked.push_back(arm->sent.size());
    if (silent_learner) return std::nullopt;
    CollisionSighting c;
    c.id = id;
    return c;
  }
  void setCollisionLearning(bool enabled) override { learning.push_back(enabled); }
  std::vector<std::uint32_t> asked, missing, collisions_asked;
  /// With `arm` set: the commands sent when each observation (body or collision) was asked for.
  const FakeArm* arm = nullptr;
  std::vector<std::size_t> sent_when_asked;
  std::vector<bool> learning;
  bool has_grid = true;
  bool silent_learner = false;  ///< no verdict at all, as when the collision learner is gone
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
  double seconds() const override { return now_s; }  // still: no pace in the lines unless a test moves it
  std::vector<Progress> reports;
  double now_s = 0.0;
  std::vector<std::string> lines, warnings;
};

}  // namespace testing
}  // namespace experiment
}  // namespace visual_collision_learning

// For the reaching and avoidance phases.
namespace visual_collision_learning {
namespace experiment {
namespace testing {

/// FakePerception whose tracked body stands at px = kPxPerRad * q, q the arm's posture after the command: a
/// goal's target pixel then says at which posture it was observed.
class PostureTrackingPerception : public FakePerception {
 public:
  static constexpr double kPxPerRad = 100.0;
  explicit PostureTrackingPerception(const FakeArm& arm) : arm_(arm) {}
  std::optional<BodySighting> trackedBody(std::uint32_t id, double timeout_s) override {
    std::optional<BodySighting> b = body(id, timeout_s);
    if (b) b->position = kPxPerRad * arm_.steps.at(id - 1).q_after;
    return b;
  }

 private:
  const FakeArm& arm_;
};

/// Answers the k-th goal with outcomes[k] (success in 3 steps once they run out) and records it, with the arm's
/// posture and the obstacles in place when it came; throws PortError while !answering, as when no planner runs.
class FakeReach : public ReachPort {
 public:
  struct Goal {
    Eigen::Vector2d target_px;
    std::uint32_t max_steps;
    double timeout_s;
    Eigen::Vector2d q;                         ///< the arm's posture [rad]
    std::vector<ObstaclePlacement> obstacles;  ///< the scene's last setObstacles
  };
  FakeReach(const FakeArm& arm, const FakeScene& scene) : arm_(arm), scene_(scene) {}
  ReachOutcome reach(const Eigen::Vector2d& target_px, std::uint32_t max_steps, double timeout_s) override {
    if (!answering) throw PortError("no reach action server within " + std::to_string(timeout_s) + " s");
    const Eigen::Vector2d q = arm_.steps.empty() ? Eigen::Vector2d::Zero() : arm_.steps.back().q_after;
    goals.push_back({target_px, max_steps, timeout_s, q,
                     scene_.calls.empty() ? std::vector<ObstaclePlacement>{} : scene_.calls.back()});
    if (goals.size() <= outcomes.size()) return outcomes[goals.size() - 1];
    ReachOutcome ok;
    ok.success = true;
    ok.steps = 3;
    ok.shortest_steps = 2;
    return ok;
  }
  std::vector<Goal> goals;
  std::vector<ReachOutcome> outcomes;
  bool answering = true;

 private:
  const FakeArm& arm_;
  const FakeScene& scene_;
};

/// The paper's joint range (the default scene's): q1 in [0, 50] deg, q2 in [50, 150] deg.
inline JointLimits paperLimits() {
  JointLimits l;
  l.q_min = Eigen::Vector2d(0.0, jacobian::degToRad(50));
  l.q_max = Eigen::Vector2d(jacobian::degToRad(50), jacobian::degToRad(150));
  return l;
}

/// The posture at which PostureTrackingPerception sees the body at `target_px`.
inline Eigen::Vector2d postureOf(const Eigen::Vector2d& target_px) {
  return target_px / PostureTrackingPerception::kPxPerRad;
}

}  // namespace testing
}  // namespace experiment
}  // namespace visual_collision_learning

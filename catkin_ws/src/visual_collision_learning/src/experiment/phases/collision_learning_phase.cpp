#include "visual_collision_learning/experiment/phases/collision_learning_phase.h"

#include "visual_collision_learning/common/config_error.h"
#include "visual_collision_learning/experiment/obstacle_layout.h"
#include "visual_collision_learning/experiment/progress_rate.h"

#include <cmath>
#include <cstdio>

namespace visual_collision_learning {
namespace experiment {

std::unique_ptr<Phase> makeCollisionLearningPhase(ConfigSource& config) {
  CollisionLearningPhase::Config c;
  auto vec2 = [&](const std::string& key) {
    const std::vector<double> v = config.numbers(key, 2);
    return Eigen::Vector2d(v[0], v[1]);
  };
  auto range = [&](const std::string& key, double hi) {
    const Eigen::Vector2d r = vec2(key);
    if (!(r[0] >= 0 && r[0] <= r[1] && r[1] <= hi)) {
      throw ConfigError(config.fullName(key), "need [min, max] with 0 <= min <= max <= " + std::to_string(hi) + " rad");
    }
    return r;
  };
  c.episodes = config.integer("episodes", 0, 100000);
  c.back_off = range("back_off", 1.0);
  c.spread = config.number("spread");
  if (!(c.spread >= 0 && c.spread < 1)) throw ConfigError(config.fullName("spread"), mustBe("in [0, 1) rad", c.spread));
  c.push = range("push", 0.5);
  if (!(c.push[0] > 0)) throw ConfigError(config.fullName("push"), "the smallest push must be > 0 rad");
  c.push_q1 = config.number("push_q1");
  if (!(c.push_q1 >= 0 && c.push_q1 < 0.5)) throw ConfigError(config.fullName("push_q1"), mustBe("in [0, 0.5) rad", c.push_q1));
  c.max_pushes = config.integer("max_pushes", 1, 1000);
  c.test_images = config.integer("test_images", 0, 100000);
  c.test_approaches = config.integer("test_approaches", 0, 100000);
  c.near = range("near", 1.0);
  c.timeout = config.number("timeout");
  if (!(c.timeout > 0)) throw ConfigError(config.fullName("timeout"), mustBe("> 0 s", c.timeout));
  return std::make_unique<CollisionLearningPhase>(c);
}

double CollisionLearningPhase::uniform(double lo, double hi) {
  return lo + (static_cast<double>(rng_()) / 4294967296.0) * (hi - lo);  // integer draws: the same on every machine
}

Eigen::Vector2d CollisionLearningPhase::clampToLimits(const Eigen::Vector2d& q) const {
  return q.cwiseMax(limits_.q_min).cwiseMin(limits_.q_max);
}

ArmStep CollisionLearningPhase::send(PhaseContext& context, const Eigen::Vector2d& q, ArmPort::Mode mode) {
  if (window_) window_->beforeSend();
  return context.arm.move(q, mode);
}

void CollisionLearningPhase::observe(PhaseContext& context, const ArmStep& step, const std::string& set) {
  auto wait = [this, &context, set, id = step.id]() {
    missing_->record(context.progress, id, context.perception.collision(id, config_.timeout).has_value(),
                     config_.timeout);
    ++progress_.index;
    progress_.probe_set = set;
    progress_.probe_id = id;
    context.progress.report(progress_);
  };
  if (window_) {
    window_->observe(wait);
  } else {
    wait();
  }
}

int CollisionLearningPhase::approach(PhaseContext& context, const Eigen::Vector2d& touch, const std::string& set,
                                     bool push_again) {
  const Eigen::Vector2d start =
      clampToLimits(touch + Eigen::Vector2d(uniform(-config_.spread, config_.spread), -uniform(config_.back_off[0], config_.back_off[1])));
  observe(context, send(context, start, ArmPort::Mode::kAbsolute), set);
  int images = 1;
  for (int k = 0; k < config_.max_pushes; ++k) {
    const Eigen::Vector2d dq(uniform(-config_.push_q1, config_.push_q1), uniform(config_.push[0], config_.push[1]));
    const ArmStep step = send(context, dq, ArmPort::Mode::kRelative);
    observe(context, step, set);
    ++images;
    // The driver may read the joints to end the approach; the learner decides from vision alone.
    const bool stopped_short = (step.q_after - step.q_before - step.dq_commanded).norm() > 1e-6;
    if (stopped_short || step.clamped) {
      if (push_again) {  // a push into the box that cannot move at all: the paper's x(t + dt) = x(t)
        observe(context, send(context, dq, ArmPort::Mode::kRelative), set);
        ++images;
      }
      break;
    }
  }
  return images;
}

void CollisionLearningPhase::testSet(PhaseContext& context, const Eigen::Vector2d& touch, const std::string& set) {
  // The learner only recognises here, and an approach ends on the arm's answer, not on the verdict: open loop.
  window_ = std::make_unique<ObservationWindow>(context.commands_in_flight);
  int images = 0;
  for (int a = 0; a < config_.test_approaches && images < config_.test_images; ++a) {
    images += approach(context, touch, set, false);
  }
  // Then postures near the box: most free, some within the contact distance.
  while (images < config_.test_images) {
    const Eigen::Vector2d q =
        clampToLimits(touch + Eigen::Vector2d(uniform(-config_.spread, config_.spread), -uniform(config_.near[0], config_.near[1])));
    observe(context, send(context, q, ArmPort::Mode::kAbsolute), set);
    ++images;
  }
  window_->drain();  // before the scene changes
  window_.reset();
  context.progress.info("[collision_learning] " + set + ": " + std::to_string(images) + " test images");
}

void CollisionLearningPhase::place(PhaseContext& context, const Eigen::Vector2d& touch, const std::string& name) {
  // First clear the way and back the arm off, so that the box never lands on it.
  clearWorkspace(context);
  context.arm.move(clampToLimits(touch - Eigen::Vector2d(0.0, config_.back_off[1])), ArmPort::Mode::kAbsolute);
  if (!context.scene) {
    char line[200];
    std::snprintf(line, sizeof(line), "place the box beside link 2 so that it touches it at q = (%.3f, %.3f) rad",
                  touch[0], touch[1]);
    context.progress.warn(line);
    return;
  }
  context.scene->setObstacles(
      {testBoxAt(context.scene->description(), touch, name)});
}

void CollisionLearningPhase::run(PhaseContext& context) {
  limits_ = context.arm.jointLimits();
  rng_.seed(context.seed * 2654435761u + 101u);
  const sim::TestBoxConfig box = context.scene ? context.scene->description().test_box : sim::TestBoxConfig{};
  const Eigen::Vector2d a = postureAtFraction(limits_, box.place_a), b = postureAtFraction(limits_, box.place_b);
  const auto total = static_cast<std::uint32_t>(2 * config_.test_images);
  progress_ = Progress{"collision_learning", "collision_learning", 0, total, 0, false};
  missing_ = std::make_unique<MissingObservations>("collision_learning", "verdict (collision_state)",
                                                   "the collision learner running", kMaxMissingVerdicts);
  context.progress.report(progress_);
  if (context.scene) {
    const ObstaclePlacement pa = testBoxAt(context.scene->description(), a, "box_a");
    const ObstaclePlacement pb = testBoxAt(context.scene->description(), b, "box_b");
    char line[200];
    std::snprintf(line, sizeof(line), "[collision_learning] box at A (%.3f, %.3f) m, at B (%.3f, %.3f) m: %.3f m apart",
                  pa.position.x(), pa.position.y(), pb.position.x(), pb.position.y(), (pa.position - pb.position).norm());
    context.progress.info(line);
  }
  place(context, a, "box_a");
  context.perception.setCollisionLearning(true);
  const ProgressRate pace(context.progress);
  for (int e = 0; e < config_.episodes; ++e) {
    approach(context, a, "collision_learning", true);
    if ((e + 1) % 10 == 0 || e + 1 == config_.episodes) {
      context.progress.info("[collision_learning] " + std::to_string(e + 1) + "/" + std::to_string(config_.episodes) +
                            " approaches to the box at A" +
                            pace.suffix(static_cast<std::uint32_t>(e + 1), static_cast<std::uint32_t>(config_.episodes)));
    }
  }
  context.perception.setCollisionLearning(false);
  testSet(context, a, "collision_test_a");
  place(context, b, "box_b");
  testSet(context, b, "collision_test_b");
  clearWorkspace(context);
  missing_->summarise(context.progress);
  progress_.probe_set = "collision_learning";
  progress_.probe_id = 0;
  progress_.phase_done = true;
  context.progress.report(progress_);
}

}  // namespace experiment
}  // namespace visual_collision_learning

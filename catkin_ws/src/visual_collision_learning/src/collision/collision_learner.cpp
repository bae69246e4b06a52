#include "visual_collision_learning/collision/collision_learner.h"

#include <algorithm>
#include <chrono>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "visual_collision_learning/collision/config_error.h"
#include "visual_collision_learning/collision/jacobian_transition_model.h"
#include "visual_collision_learning/collision/recognizer_factory.h"
#include "visual_collision_learning/collision/static_transition_model.h"

namespace visual_collision_learning {
namespace collision {

namespace {

const CollisionLearnerConfig& validated(const CollisionLearnerConfig& config) {
  config.validate();
  return config;
}

template <typename T>
std::shared_ptr<const T> nonNull(std::shared_ptr<const T> p, const char* what) {
  if (!p) throw std::invalid_argument(std::string("CollisionLearner: the ") + what + " is null");
  return p;
}

std::vector<std::unique_ptr<StateTransitionModel>> jacobianOnly(std::shared_ptr<const jacobian::JacobianGrid> grid) {
  std::vector<std::unique_ptr<StateTransitionModel>> models;
  models.push_back(std::make_unique<JacobianTransitionModel>(std::move(grid)));
  return models;
}

/// The paper's second model, Eq. 6, for every transition no model accounts for.
std::unique_ptr<StateTransitionModel> makeStaticModel(const Transition&, const Eigen::Vector2d&) {
  return std::make_unique<StaticTransitionModel>();
}

void checkMatches(const vision::MatchResult& m, const vision::FeatureSet& before, const vision::FeatureSet& after) {
  auto inside = [](int i, const vision::FeatureSet& f) { return i >= 0 && static_cast<std::size_t>(i) < f.size(); };
  for (const vision::Match& match : m.matches) {
    if (!inside(match.before, before) || !inside(match.after, after)) {
      std::ostringstream s;
      s << "CollisionLearner::step: match " << match.before << " -> " << match.after << " is outside the frames ("
        << before.size() << " and " << after.size() << " keypoints)";
      throw std::invalid_argument(s.str());
    }
  }
  for (int i : m.unmatched_after) {
    if (!inside(i, after)) {
      throw std::invalid_argument("CollisionLearner::step: unmatched after-index " + std::to_string(i) +
                                  " is outside the after frame");
    }
  }
}

}  // namespace

void LocalMotionConfig::validate() const {
  if (!(radius_px > 0.0 && radius_px <= 1e4)) {
    throw ConfigError("collision.local_motion.radius_px", mustBe("in (0, 1e4]", radius_px));
  }
  if (min_matches < 1 || min_matches > 100000) {
    throw ConfigError("collision.local_motion.min_matches", mustBe("in [1, 100000]", min_matches));
  }
  if (veto_min_matches < 0 || veto_min_matches > 100000) {
    throw ConfigError("collision.local_motion.veto_min_matches", mustBe("in [0, 100000]", veto_min_matches));
  }
  if (!(veto_fraction > 0.0 && veto_fraction <= 1.0)) {
    throw ConfigError("collision.local_motion.veto_fraction", mustBe("in (0, 1]", veto_fraction));
  }
}

void CollisionLearnerConfig::validate() const {
  switcher.validate();
  blocked.validate();
  local_motion.validate();
  filter.validate();
  memory.validate();
  paper.validate();
  consistent.validate();
  geometric_learning.validate();
  geometric.validate();
  if (geometric.min_inliers > geometric_learning.min_features) {
    throw ConfigError("collision.geometric.min_inliers",
                      mustBe("<= collision.geometric.min_features (" + std::to_string(geometric_learning.min_features) +
                                 "): an obstacle of fewer features could never be posed",
                             geometric.min_inliers));
  }
  scene_memory.validate();
  const std::vector<std::string> known = recognizerNames();
  for (std::size_t i = 0; i < recognizers.size(); ++i) {
    if (std::find(known.begin(), known.end(), recognizers[i]) == known.end()) {
      throw ConfigError("collision.recognizers",
                        "must be one of paper, consistent, geometric, got '" + recognizers[i] + "'");
    }
    if (std::find(recognizers.begin(), recognizers.begin() + static_cast<std::ptrdiff_t>(i), recognizers[i]) !=
        recognizers.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw ConfigError("collision.recognizers", "'" + recognizers[i] + "' is listed twice");
    }
  }
  try {
    matching.validate();
  } catch (const ConfigError& e) {
    // "matching.<field>: <problem>" -> "collision.matching.<field>: <problem>"
    const std::string what = e.what();
    throw ConfigError("collision." + e.parameter(), what.substr(std::min(what.size(), e.parameter().size() + 2)));
  }
}

std::string toString(ObservationSource source) {
  switch (source) {
    case ObservationSource::kNone:
      return "none";
    case ObservationSource::kBodyDetector:
      return "body_detector";
    case ObservationSource::kLocalMotion:
      return "local_motion";
    case ObservationSource::kVetoMotion:
      return "veto_motion";
  }
  return "unknown";
}

namespace {

RecognizerConfigs recognizerConfigs(const CollisionLearnerConfig& c) { return {c.paper, c.consistent, c.geometric}; }

vision::NoiseStoreLimits bodyFeatureLimits() {
  vision::NoiseStoreLimits limits;
  limits.dedup_px = 2.0;
  limits.dedup_distance = 150.0;
  limits.max_entries = 20000;
  return limits;
}

}  // namespace

CollisionLearner::CollisionLearner(const CollisionLearnerConfig& config,
                                   std::shared_ptr<const jacobian::JacobianGrid> grid,
                                   std::shared_ptr<const vision::NoiseFeatureStore> noise)
    : config_(validated(config)),
      grid_(nonNull(std::move(grid), "Jacobian grid")),
      noise_(nonNull(std::move(noise), "noise feature store")),
      memory_(std::make_shared<CollisionFeatureMemory>(config_.memory)),
      geometry_(std::make_shared<ContactGeometry>()),
      contact_learner_(config_.geometric_learning),
      matcher_(config_.matching),
      switcher_(jacobianOnly(grid_), &makeStaticModel, config_.switcher),
      body_features_(bodyFeatureLimits()),
      scene_(config_.scene_memory) {
  for (const std::string& name : config_.recognizers) {
    recognizers_.push_back(makeCollisionRecognizer(name, memory_, geometry_, recognizerConfigs(config_)));
  }
}

void CollisionLearner::setLiveConfig(const CollisionLearnerConfig& config) {
  config.validate();
  std::vector<std::unique_ptr<CollisionRecognizer>> recognizers;
  for (const std::string& name : config_.recognizers) {  // the same recognisers, on the same memory
    recognizers.push_back(makeCollisionRecognizer(name, memory_, geometry_, recognizerConfigs(config)));
  }
  switcher_.setConfig(config.switcher);  // the last that can throw
  recognizers_ = std::move(recognizers);
  config_.switcher = config.switcher;
  config_.paper = config.paper;
  config_.consistent = config.consistent;
  config_.geometric = config.geometric;
}

std::string CollisionLearner::setLearning(bool enabled) {
  config_.learning = enabled;
  if (enabled || !contact_learner_.started()) return "";
  std::string why;
  std::optional<ContactGeometry> learnt = contact_learner_.finish(&why);
  if (!learnt) return "contact geometry not learnt (the one before is kept): " + why;
  *geometry_ = std::move(*learnt);
  return "contact geometry learnt: " + why;
}

void CollisionLearner::loadGeometry(const std::string& path) { *geometry_ = ContactGeometry::load(path); }

void CollisionLearner::setJacobianGrid(std::shared_ptr<const jacobian::JacobianGrid> grid) {
  grid_ = nonNull(std::move(grid), "Jacobian grid");
  switcher_.replaceModel(0, std::make_unique<JacobianTransitionModel>(grid_));
}

void CollisionLearner::setNoiseStore(std::shared_ptr<const vision::NoiseFeatureStore> noise) {
  noise_ = nonNull(std::move(noise), "noise feature store");
}

void CollisionLearner::addBodyFeatures(const vision::FeatureSet& after, const std::vector<int>& members) {
  body_features_.add(after, members);
}

void CollisionLearner::loadMemory(const std::string& path) {
  *memory_ = CollisionFeatureMemory::load(path, config_.memory);
}

StepReport CollisionLearner::step(const StepInput& input) {
  const auto start = std::chrono::steady_clock::now();

  // Every check before anything changes.
  for (const auto* frame : {&input.before, &input.after}) {
    const std::string bad = frame->validationError();
    if (!bad.empty()) {
      throw std::invalid_argument(std::string("CollisionLearner::step: ") +
                                  (frame == &input.before ? "before" : "after") + " frame: " + bad);
    }
  }
  if (!input.q_before.allFinite() || !input.q_after.allFinite() || !input.dq_commanded.allFinite()) {
    throw std::invalid_argument("CollisionLearner::step: q_before, q_after or dq_commanded is not finite");
  }
  if ((input.body_before.known && !input.body_before.position_px.allFinite()) ||
      (input.body_after.known && !input.body_after.position_px.allFinite())) {
    throw std::invalid_argument("CollisionLearner::step: a known body position is not finite");
  }
  if (input.matches) checkMatches(*input.matches, input.before, input.after);
  // Matched only when something needs it (emerged_every_step says why).
  std::optional<vision::MatchResult> computed;
  const auto matches = [&]() -> const vision::MatchResult& {
    if (input.matches) return *input.matches;
    if (!computed) computed = matcher_.match(input.before, input.after);
    return *computed;
  };

  StepReport report;
  report.measured_dq = input.q_after - input.q_before;
  report.joints_blocked =
      input.dq_commanded.norm() > 0.0 && report.measured_dq.norm() < 0.5 * input.dq_commanded.norm();
  report.body_before = input.body_before.known ? input.body_before : tracked_;

  bool have_jacobian = false;
  try {
    report.predicted_motion_px = JacobianTransitionModel(grid_).predictedMotion(input.q_before, input.dq_commanded);
    have_jacobian = true;
  } catch (const PredictionUnavailable& e) {
    report.reason = e.what();
  }

  if (!report.body_before.known) {
    report.reason = "x(t) unknown: no body position before the command";
  } else {
    const Eigen::Vector2d x_t = report.body_before.position_px;
    // x(t + dt).
    if (input.body_after.known) {
      report.observation = ObservationSource::kBodyDetector;
      report.observed_px = input.body_after.position_px;
    } else {
      const LocalMotionConfig& lm = config_.local_motion;
      report.local_motion = observedBodyMotion(input.before, input.after, matches(), x_t, lm.radius_px, lm.min_matches);
      const double expected = report.predicted_motion_px.norm();
      if (have_jacobian && lm.veto_min_matches > 0 && expected > 0.0) {
        report.moved_as_predicted =
            bodyMotionAsPredicted(input.before, input.after, matches(), x_t, lm.radius_px, report.predicted_motion_px,
                                  lm.veto_fraction * expected, lm.veto_min_matches);
      }
      if (report.moved_as_predicted.valid) {
        report.observation = ObservationSource::kVetoMotion;
        report.observed_px = x_t + report.moved_as_predicted.displacement_px;
      } else if (report.local_motion.valid) {
        report.observation = ObservationSource::kLocalMotion;
        report.observed_px = x_t + report.local_motion.displacement_px;
      } else {
        report.reason = "no observation of x(t + dt): the body was not found and " + report.local_motion.reason;
      }
    }
    if (report.observation != ObservationSource::kNone) {
      report.observed_motion_px = report.observed_px - x_t;
    }
    if (have_jacobian && report.observation != ObservationSource::kNone) {
      report.blocked = isBlockedTransition(report.predicted_motion_px, report.observed_motion_px, config_.blocked);
      Transition transition;
      transition.x = x_t;
      transition.q = input.q_before;
      transition.dq = input.dq_commanded;
      // A model is created only for a blocked transition: an unexplained free one is a bad observation.
      report.switching = switcher_.evaluate(transition, report.observed_px, report.blocked);
      report.evaluated = report.switching.responsible >= 0;
      report.reason = report.switching.reason;
      report.responsible_model = report.switching.responsible;
      if (report.responsible_model >= 0) {
        report.responsible_name = switcher_.model(static_cast<std::size_t>(report.responsible_model)).name();
      }
      // Memorised below, once the emerged features are known.
      report.learned = report.blocked && report.responsible_model > 0 && config_.learning;
    }
  }

  // What emerged: against this step's before frame if the body moved in it, else against the before frame of the
  // last step in which it did (the paper's "features that emerge in this new transition for the first time").
  const bool moved = report.observation != ObservationSource::kNone &&
                     report.observed_motion_px.norm() >= config_.blocked.still_px;
  const bool against_before = !config_.emerged_since_last_move || moved || !last_moving_before_ ||
                              report.observation == ObservationSource::kNone;
  // Counted where they are memorised from, when asked, and for free where this step's frames were matched anyway.
  report.emerged_counted = config_.emerged_every_step || report.learned ||
                           (against_before && (input.matches.has_value() || computed.has_value()));
  if (report.emerged_counted && against_before) {
    report.emerged = emergedFeatures(input.after, matches());
  } else if (report.emerged_counted) {
    report.emerged = emergedFeatures(input.after, matcher_.match(*last_moving_before_, input.after));
    report.emerged_since_earlier_frame = true;
  }
  if (moved) last_moving_before_ = input.before;
  // The arm left this posture freely: what its frame shows is no contact's.
  if (config_.scene_memory.enabled && moved && !report.blocked) scene_.add(input.before);
  if (report.learned) {
    report.filtered =
        filterEmerged(input.after, report.emerged, *noise_, report.body_before.position_px, config_.filter, &body_features_,
                      config_.scene_memory.enabled ? &scene_ : nullptr);
    for (int i : report.filtered.kept) {
      if (memory_->add(CollisionFeature::fromFrame(input.after, i, input.q_before, input.dq_commanded,
                                                   report.body_before.position_px))) {
        report.memorised.push_back(i);
      }
    }
  }

  // Track x.
  if (report.evaluated && report.blocked) {
    tracked_ = report.body_before;
  } else if (report.observation != ObservationSource::kNone) {
    tracked_ = BodyEstimate{true, report.observed_px};
  } else if (input.body_after.known) {
    tracked_ = input.body_after;
  } else {
    tracked_ = BodyEstimate();
  }
  report.body_tracked = tracked_;
  // The geometric learner: every frame of the session (what stays still), the blocked postures (the locus).
  if (config_.learning && input.after_depth) {
    report.geometry_note = contact_learner_.addFrame(input.after, *input.after_depth);
    if (report.learned && report.geometry_note.empty()) {
      report.geometry_note = contact_learner_.addContact(report.body_before.position_px, *input.after_depth);
    }
  }
  report.model_names = switcher_.modelNames();
  report.memory_size = memory_->size();

  RecognitionContext context;
  context.body_known = tracked_.known;
  context.body_px = tracked_.position_px;
  context.depth = input.after_depth;
  for (const auto& recognizer : recognizers_)
    report.recognitions.push_back(recognizer->recognize(input.after, context));

  report.processing_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace collision
}  // namespace visual_collision_learning

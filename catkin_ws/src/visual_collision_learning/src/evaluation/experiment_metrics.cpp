#include "visual_collision_learning/evaluation/experiment_metrics.h"

#include "visual_collision_learning/common/atomic_file.h"
#include "visual_collision_learning/evaluation/error_statistics.h"

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <string>
#include <utility>

namespace visual_collision_learning {
namespace evaluation {

void EvaluationConfig::setScene(const sim::SceneConfig& scene) {
  arm = scene.arm;
  camera = sim::makeStereoRig(scene.camera).left;
  camera_noise_stddev = scene.pixel_noise_stddev;
}

void EvaluationConfig::validate() const {
  if (learner_body != "tracked" && learner_body != "cluster") {
    throw ConfigError("body_source", "must be tracked or cluster, got '" + learner_body + "'");
  }
  if (!(near_link_px > 0 && near_link_px < 200)) throw ConfigError("near_link_px", mustBe("in (0, 200) px", near_link_px));
  if (!(match_tolerance_px > 0 && match_tolerance_px < 50)) {
    throw ConfigError("match_tolerance_px", mustBe("in (0, 50) px", match_tolerance_px));
  }
  for (std::size_t k = 0; k < match_tolerances_px.size(); ++k) {
    const std::string name = "match_tolerances_px[" + std::to_string(k) + "]";
    const double t = match_tolerances_px[k];
    if (!(t > 0 && t < 50)) throw ConfigError(name, mustBe("in (0, 50) px", t));
    // Two equal tolerances would write one key of at_px twice.
    for (std::size_t e = 0; e < k; ++e) {
      if (match_tolerances_px[e] == t) throw ConfigError(name, mustBe("unlike the others", t));
    }
  }
  if (!(contact_distance_m >= 0 && contact_distance_m <= 0.2)) {
    throw ConfigError("contact_distance", mustBe("in [0, 0.2] m", contact_distance_m));
  }
  if (!(camera_noise_stddev >= 0 && std::isfinite(camera_noise_stddev))) {
    throw ConfigError("scene.simulation.pixel_noise_stddev", mustBe(">= 0", camera_noise_stddev));
  }
}

namespace {

const EvaluationConfig& validated(const EvaluationConfig& config) {
  config.validate();
  return config;
}

}  // namespace

ExperimentMetrics::ExperimentMetrics(const EvaluationConfig& config)
    : config_(validated(config)),
      primary_matcher_(config.primary_matcher),
      matches_(config.match_tolerance_px, config.match_tolerances_px),
      jacobian_(config.arm, config.camera),
      collision_(config.contact_distance_m),
      collision_moved_(config.contact_distance_m) {}

void ExperimentMetrics::addCollisionVerdicts(std::uint32_t id, const std::vector<std::string>& recognizers,
                                             const std::vector<bool>& collision) {
  if (default_recognizer_.empty() && !recognizers.empty()) default_recognizer_ = recognizers.front();
  for (std::size_t k = 0; k < recognizers.size() && k < collision.size(); ++k) {
    collision_.addVerdict(recognizers[k], id, collision[k]);
    collision_moved_.addVerdict(recognizers[k], id, collision[k]);
  }
}

void ExperimentMetrics::addProbe(const std::string& phase, std::uint32_t id) {
  if (phase == kBodyAcquisitionPhase) {
    bodies_.addProbe(id);
    matches_.addProbe(id);
  } else if (phase == kJacobianLearningPhase) {
    jacobian_.addLearningProbe(id);
  } else if (phase == kJacobianPredictionPhase) {
    jacobian_.addHeldOutProbe(id);
  } else if (phase == kJacobianSequencePhase) {
    jacobian_.addSequenceProbe(id);
  } else if (phase == kCollisionTestPhase) {
    collision_.addImage(id);
  } else if (phase == kCollisionMovedTestPhase) {
    collision_moved_.addImage(id);
  }
}

std::string ExperimentMetrics::bodyAcquisitionProgress() const {
  const BodyTally t = bodies_.tally(primary_matcher_);
  const MatchTally h = matches_.tally(primary_matcher_);
  char line[160];
  std::snprintf(line, sizeof line, "body found %.1f%%, around link %.1f%%, on link %.1f%%; hand matches right %.1f%%",
                100.0 * rate(t.found, t.poses), 100.0 * rate(t.near, t.poses), 100.0 * rate(t.on, t.poses),
                100.0 * rate(h.counts.success, h.counts.features));
  return line;
}

Json ExperimentMetrics::toJson(const jacobian::JacobianGrid* grid, double wall_s) const {
  Json root = Json::object();
  run_.writeTo(root);
  root["camera_noise_stddev"] = config_.camera_noise_stddev;
  Json arm = Json::object(), lengths = Json::array(), widths = Json::array();
  for (int k = 0; k < 2; ++k) {
    lengths.push_back(config_.arm.link_length[k]);
    widths.push_back(config_.arm.link_width[k]);
  }
  arm["link_length_m"] = std::move(lengths);
  arm["link_width_m"] = std::move(widths);
  root["arm"] = std::move(arm);
  if (bodies_.hasData()) root["body_extraction"] = bodies_.block(primary_matcher_);
  if (matches_.hasData()) root["sift_matching"] = matches_.block(primary_matcher_);
  if (tracking_.hasData()) root["body_tracking"] = tracking_.block();
  if (cluster_.hasData()) root["body_cluster"] = cluster_.block();
  if (grid && jacobian_.hasData()) root["jacobian"] = jacobian_.block(*grid, tracking_.meanPoint());
  if (collision_.hasData()) root["collision_detection"] = collision_.block(default_recognizer_);
  if (collision_moved_.hasData()) root["collision_detection_moved"] = collision_moved_.block(default_recognizer_);
  for (const char* phase : {kReachingPhase, kAvoidancePhase}) {
    if (reach_.hasGoals(phase)) root[phase] = reach_.block(phase);
  }
  root["timing"] = timing_.block(wall_s);
  return root;
}

void ExperimentMetrics::write(const std::string& path, const jacobian::JacobianGrid* grid, double wall_s) const {
  writeFileAtomically(path, toJson(grid, wall_s).dump());
}

}  // namespace evaluation
}  // namespace visual_collision_learning

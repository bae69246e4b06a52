#pragma once

#include "visual_collision_learning/common/config_error.h"
#include "visual_collision_learning/common/json.h"
#include "visual_collision_learning/evaluation/body_extraction_accumulator.h"
#include "visual_collision_learning/evaluation/body_tracking_accumulator.h"
#include "visual_collision_learning/evaluation/collision_detection_accumulator.h"
#include "visual_collision_learning/evaluation/jacobian_accumulator.h"
#include "visual_collision_learning/evaluation/reach_accumulator.h"
#include "visual_collision_learning/evaluation/run_status_accumulator.h"
#include "visual_collision_learning/evaluation/sift_matching_accumulator.h"
#include "visual_collision_learning/evaluation/timing_accumulator.h"
#include "visual_collision_learning/jacobian/jacobian_grid.h"
#include "visual_collision_learning/sim/pinhole_camera.h"
#include "visual_collision_learning/sim/scene_config.h"

#include <cstdint>
#include <string>
#include <vector>

namespace visual_collision_learning {
namespace evaluation {

/// The phases the driver labels its probes with (ExperimentStatus.phase with a probe_id).
constexpr const char* kBodyAcquisitionPhase = "body_acquisition";
constexpr const char* kJacobianLearningPhase = "jacobian_learning";
constexpr const char* kJacobianPredictionPhase = "jacobian_prediction";  ///< held-out probes
constexpr const char* kJacobianSequencePhase = "jacobian_sequence";      ///< chained relative probes
constexpr const char* kCollisionTestPhase = "collision_test_a";          ///< Table 1 at the learning place
constexpr const char* kCollisionMovedTestPhase = "collision_test_b";     ///< Table 1 at the moved place

/// What the evaluation needs to know beyond the data: thresholds and the ground truth of the scene.
struct EvaluationConfig {
  double near_link_px = 15.0;       ///< "around the link": within this of an arm pixel [px], in (0, 200)
  /// A hand match within this of the true position is right [px], in (0, 50): Table 2's headline, the old
  /// reference. The evaluator's own: nothing ties it to a matcher's parameter (the guided pass's radius).
  double match_tolerance_px = 3.0;
  /// Table 2 again at each of these [px] (`sift_matching.at_px`), each in (0, 50), no two equal; may be empty.
  std::vector<double> match_tolerances_px{1.0, 2.0, 3.0};
  std::string primary_matcher;      ///< the matcher scored as the run's; empty: the first primary body's
  /// The body the learners follow (their body_source): "tracked" (body/tracked) or "cluster" (the primary
  /// matcher's body). The jacobian block's per-command observations — held-out, sequential, the cells' truth —
  /// are that body's, so that each is judged against the point the estimator learnt from.
  std::string learner_body = "tracked";
  sim::ArmConfig arm;               ///< the scene's arm
  sim::PinholeCamera camera;        ///< the scene's left camera
  double contact_distance_m = 0.01; ///< an image shows a collision when the arm is this close to an obstacle [m], in [0, 0.2]
  /// The scene's simulation/pixel_noise_stddev [intensity levels of 255], >= 0: written as `camera_noise_stddev`,
  /// so that a report says which noise level its run had.
  double camera_noise_stddev = 0.0;
  /// The ground truth of `scene` (after its overrides, e.g. noise:=): its arm, its left camera, its pixel noise.
  void setScene(const sim::SceneConfig& scene);
  bool learnersFollowTracked() const { return learner_body == "tracked"; }
  /// @throws ConfigError naming the field ("body_source" for learner_body, "near_link_px", "match_tolerance_px", "match_tolerances_px[i]",
  /// "contact_distance", "scene.simulation.pixel_noise_stddev") and its range.
  void validate() const;
};

/// Every block of metrics.json, from plain data: route each datum to its accumulator (probes by phase through
/// addProbe), then toJson(). The same class evaluates a live run (the evaluator nodelet) or a recorded one.
class ExperimentMetrics {
 public:
  /// @throws ConfigError when `config` is out of range.
  explicit ExperimentMetrics(const EvaluationConfig& config);

  /// A probe the driver labelled with `phase`; probes of other phases are not scored.
  void addProbe(const std::string& phase, std::uint32_t id);

  /// The primary matcher, if none is configured yet (the first primary body's matcher names it).
  void notePrimaryMatcher(const std::string& matcher) {
    if (primary_matcher_.empty()) primary_matcher_ = matcher;
  }
  const std::string& primaryMatcher() const { return primary_matcher_; }
  const EvaluationConfig& config() const { return config_; }

  /// The least arm-obstacle distance after command `id` [m] (ground truth), for Table 1.
  void addObstacleDistance(std::uint32_t id, double distance_m) {
    collision_.addTruth(id, distance_m);
    collision_moved_.addTruth(id, distance_m);
  }
  /// Each recogniser's verdict on the image after command `id` (collision_state); the first is the default.
  void addCollisionVerdicts(std::uint32_t id, const std::vector<std::string>& recognizers, const std::vector<bool>& collision);

  BodyExtractionAccumulator& bodies() { return bodies_; }
  SiftMatchingAccumulator& matches() { return matches_; }
  BodyTrackingAccumulator& tracking() { return tracking_; }  ///< body/tracked: `body_tracking`
  BodyTrackingAccumulator& cluster() { return cluster_; }    ///< the primary matcher's body: `body_cluster`
  JacobianAccumulator& jacobian() { return jacobian_; }
  TimingAccumulator& timing() { return timing_; }
  RunStatusAccumulator& run() { return run_; }
  /// The `reach` goals of the driver's reaching and avoidance phases and the ground truth of their commands.
  ReachAccumulator& reach() { return reach_; }
  const BodyExtractionAccumulator& bodies() const { return bodies_; }
  const SiftMatchingAccumulator& matches() const { return matches_; }
  const BodyTrackingAccumulator& tracking() const { return tracking_; }
  const BodyTrackingAccumulator& cluster() const { return cluster_; }
  const ReachAccumulator& reach() const { return reach_; }

  /// "body found 95.0%, around link 100.0%, on link 90.0%; hand matches right 48.7%": the primary matcher over
  /// the body-acquisition probes so far, for a progress log.
  std::string bodyAcquisitionProgress() const;

  /// seed, aborted, phases, camera_noise_stddev; arm: {link_length_m: [link 1, link 2] (joint to joint, joint to
  /// tip), link_width_m: [link 1, link 2]} [m], the scene's (its rendered box per link runs half a width past each
  /// end, see sim::ArmKinematics::linkBoxSize), for drawing body_tracking's points_mm on the links; body_extraction and sift_matching when they have probes and
  /// data; body_tracking and body_cluster when they have observations; jacobian when `grid` (the final batch grid;
  /// may be null) and learning probes are there, with tracked_point when body_tracking has a point on the arm;
  /// collision_detection and collision_detection_moved when their test sets ran; reaching and avoidance when their
  /// phase had a `reach` goal (ReachAccumulator::block: the first goal the demo, the rest the trials); timing.
  /// @param wall_s the run's wall time so far [s]
  Json toJson(const jacobian::JacobianGrid* grid, double wall_s) const;
  /// toJson() written to `path` whole or not at all (writeFileAtomically). @throws std::runtime_error naming `path`.
  void write(const std::string& path, const jacobian::JacobianGrid* grid, double wall_s) const;

 private:
  EvaluationConfig config_;
  std::string primary_matcher_;
  BodyExtractionAccumulator bodies_;
  SiftMatchingAccumulator matches_;
  BodyTrackingAccumulator tracking_, cluster_;
  JacobianAccumulator jacobian_;
  TimingAccumulator timing_;
  RunStatusAccumulator run_;
  CollisionDetectionAccumulator collision_, collision_moved_;
  ReachAccumulator reach_;
  std::string default_recognizer_;
};

}  // namespace evaluation
}  // namespace visual_collision_learning

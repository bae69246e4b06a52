#pragma once

#include "visual_collision_learning/common/message_join.h"
#include "visual_collision_learning/evaluation/body_evaluation.h"
#include "visual_collision_learning/evaluation/experiment_metrics.h"
#include "visual_collision_learning/evaluation/run_inputs.h"

#include <cstdint>
#include <functional>
#include <vector>

namespace visual_collision_learning {
namespace evaluation {

/// Joins the observations of one run with their ground truth and feeds ExperimentMetrics: the evaluator
/// nodelet's logic, ROS-free, so that a recorded run (rosbag) is evaluated by the same code as a live one.
///
/// The parts of a frame — labels, depth, ground truth, keypoints — are joined by stamp (KeyedJoin, the last
/// kFrameCapacity stamps kept); each observation waits, in any arrival order, for the parts it needs:
///  - a body observation (any matcher): the labels of its frame → BodyVerdict (judgeBody), reported to the
///    verdict callback and to metrics().bodies();
///  - the primary matcher's body is also joined by command id with the arm's step (kCommandCapacity commands
///    pending) → CommandObservation to metrics().jacobian(); if found, with the labels and depth of its frame,
///    the exact Jacobian of the surface point under it (trueJacobianSample); and it goes to metrics().cluster();
///  - a tracked body (body/tracked) goes to metrics().tracking(): for body_tracking and body_cluster each
///    observation counts on arrival, and a found one, with the labels, depth and ground truth of its frame, adds
///    the material point under it (materialPointUnder through the scene's intrinsics and the frame's camera pose,
///    into the frame's link poses);
///  - matches: ground truth and keypoints of the after frame, and everything of the before frame →
///    HandMatchCounts (evaluateHandMatching, the configured camera's intrinsics and the frame's camera pose) at
///    match_tolerance_px and at each of match_tolerances_px.
/// A judgement whose frame leaves the window before it could be made is counted in unjudged().
class RunEvaluator {
 public:
  /// Called for each judged body observation, e.g. to publish it.
  using VerdictCallback = std::function<void(const BodyInput&, const BodyVerdict&)>;
  static constexpr std::size_t kFrameCapacity = 32;
  static constexpr std::size_t kCommandCapacity = 64;

  /// @throws ConfigError when `config` is out of range.
  explicit RunEvaluator(const EvaluationConfig& config, VerdictCallback on_verdict = VerdictCallback());

  void addLabels(std::int64_t stamp_ns, const SharedImage& labels);  ///< CV_8UC1: 1 link 1, 2 link 2
  void addDepth(std::int64_t stamp_ns, const SharedImage& depth);    ///< CV_32FC1 [m], the left camera
  void addTruth(std::int64_t stamp_ns, const FrameTruth& truth);
  void addKeypoints(std::int64_t stamp_ns, const std::vector<cv::Point2f>& keypoints);  ///< the frame's, [px]
  /// A body of the primary matcher (ExperimentMetrics::primaryMatcher()) is also joined with its step when the
  /// learners follow the cluster (EvaluationConfig::learner_body).
  void addBody(const BodyInput& body);
  /// A body of the detector's configured matcher (the `body` topic): names the primary matcher if none is
  /// configured yet (ExperimentMetrics::notePrimaryMatcher), adds its processing time to the timing, then addBody().
  void addPrimaryBody(const BodyInput& body);
  /// A body/tracked observation (its matcher is not looked at); joined with its step when the learners follow it.
  void addTrackedBody(const BodyInput& body);
  void addMatches(const MatchesInput& matches);
  void addStep(const StepInput& step);

  ExperimentMetrics& metrics() { return metrics_; }
  const ExperimentMetrics& metrics() const { return metrics_; }
  /// Judgements (a body's verdict, its material point, its true Jacobian sample; matches) that never met their
  /// frame's ground truth (it came too late or not at all); one observation may need several.
  std::size_t unjudged() const { return frames_.droppedWaiters(); }

 private:
  enum FramePart : std::size_t { kLabels, kDepth, kTruth, kKeypoints };
  using FrameJoin = KeyedJoin<std::int64_t, SharedImage, SharedImage, FrameTruth, std::vector<cv::Point2f>>;
  using CommandJoin = KeyedJoin<std::uint32_t, BodyInput, StepInput>;

  void onCommand(const BodyInput& body, const StepInput& step);
  /// Counts `body` in `points` and, once its frame is there, the material point under it.
  void followPoint(BodyTrackingAccumulator& points, const BodyInput& body);
  void judgeMatches(const MatchesInput& matches, const FrameJoin::Record& before, const FrameJoin::Record& after);

  ExperimentMetrics metrics_;
  sim::ArmKinematics kinematics_;
  VerdictCallback on_verdict_;
  FrameJoin frames_;
  CommandJoin commands_;
};

}  // namespace evaluation
}  // namespace visual_collision_learning

#include "visual_collision_learning/evaluation/run_evaluator.h"

#include <algorithm>

#include "visual_collision_learning/evaluation/jacobian_evaluation.h"
#include "visual_collision_learning/evaluation/surface_point.h"

namespace visual_collision_learning {
namespace evaluation {

RunEvaluator::RunEvaluator(const EvaluationConfig& config, VerdictCallback on_verdict)
    : metrics_(config),
      kinematics_(config.arm),
      on_verdict_(std::move(on_verdict)),
      frames_(kFrameCapacity, JoinRetention::kKeep),
      commands_(kCommandCapacity, JoinRetention::kRelease,
                [this](std::uint32_t, const CommandJoin::Record& r) { onCommand(r.get<0>(), r.get<1>()); }) {}

void RunEvaluator::addLabels(std::int64_t stamp_ns, const SharedImage& labels) { frames_.put<kLabels>(stamp_ns, labels); }
void RunEvaluator::addDepth(std::int64_t stamp_ns, const SharedImage& depth) { frames_.put<kDepth>(stamp_ns, depth); }
void RunEvaluator::addTruth(std::int64_t stamp_ns, const FrameTruth& truth) {
  if (!truth.obstacle_distances.empty()) {
    metrics_.addObstacleDistance(truth.id,
                                 *std::min_element(truth.obstacle_distances.begin(), truth.obstacle_distances.end()));
  }
  // Id 0 is the simulator's first frame, before any command: no goal's.
  if (truth.id != 0) metrics_.reach().addStepTruth(truth.id, truth.hit_obstacle);
  frames_.put<kTruth>(stamp_ns, truth);
}
void RunEvaluator::addKeypoints(std::int64_t stamp_ns, const std::vector<cv::Point2f>& keypoints) {
  frames_.put<kKeypoints>(stamp_ns, keypoints);
}
void RunEvaluator::addStep(const StepInput& step) { commands_.put<1>(step.id, step); }

void RunEvaluator::addBody(const BodyInput& body) {
  if (body.matcher == metrics_.primaryMatcher()) {
    if (!metrics_.config().learnersFollowTracked()) commands_.put<0>(body.id, body);
    followPoint(metrics_.cluster(), body);
  }
  frames_.whenPresent<kLabels>(body.stamp_ns, [this, body](std::int64_t, const FrameJoin::Record& frame) {
    const cv::Point2d at(body.position_px.x(), body.position_px.y());
    const BodyVerdict v = judgeBody(frame.get<kLabels>().image, body.found, at, metrics_.config().near_link_px);
    metrics_.bodies().addVerdict(body.matcher, body.id, v);
    if (on_verdict_) on_verdict_(body, v);
  });
}

void RunEvaluator::addPrimaryBody(const BodyInput& body) {
  metrics_.notePrimaryMatcher(body.matcher);
  metrics_.timing().addBodyDetection(body.processing_ms);
  addBody(body);
}

void RunEvaluator::addTrackedBody(const BodyInput& body) {
  if (metrics_.config().learnersFollowTracked()) commands_.put<0>(body.id, body);
  followPoint(metrics_.tracking(), body);
}

void RunEvaluator::followPoint(BodyTrackingAccumulator& points, const BodyInput& body) {
  points.addObservation(body.found);
  if (!body.found) return;
  frames_.whenPresent<kLabels, kDepth, kTruth>(body.stamp_ns, [this, &points, body](std::int64_t,
                                                                                    const FrameJoin::Record& frame) {
    const FrameTruth& truth = frame.get<kTruth>();
    sim::PinholeCamera camera = metrics_.config().camera;  // the scene's intrinsics, the frame's pose
    camera.world_from_optical = truth.left_camera;
    const auto point = materialPointUnder(camera, frame.get<kLabels>().image, frame.get<kDepth>().image,
                                          body.position_px, truth.link1, truth.link2);
    if (point) points.addPoint(*point);
  });
}

void RunEvaluator::onCommand(const BodyInput& body, const StepInput& step) {
  CommandObservation o;
  o.id = step.id;
  o.body_found = body.found;
  o.body_px = body.position_px;
  o.body_displacement_px = body.displacement_px;
  o.q_before = step.q_before;
  o.q_after = step.q_after;
  metrics_.jacobian().addObservation(o);
  if (!body.found) return;
  frames_.whenPresent<kLabels, kDepth>(body.stamp_ns, [this, o](std::int64_t, const FrameJoin::Record& frame) {
    const auto sample = trueJacobianSample(kinematics_, metrics_.config().camera, frame.get<kLabels>().image,
                                           frame.get<kDepth>().image, o.body_px, o.q_before, o.q_after);
    if (sample) metrics_.jacobian().addTrueSample(o.id, *sample);
  });
}

void RunEvaluator::addMatches(const MatchesInput& matches) {
  frames_.whenPresent<kTruth, kKeypoints>(matches.stamp_ns, [this, matches](std::int64_t, const FrameJoin::Record& after) {
    frames_.whenPresent<kLabels, kDepth, kTruth, kKeypoints>(
        matches.before_stamp_ns,
        [this, matches, after](std::int64_t, const FrameJoin::Record& before) { judgeMatches(matches, before, after); });
  });
}

void RunEvaluator::judgeMatches(const MatchesInput& matches, const FrameJoin::Record& before,
                                const FrameJoin::Record& after) {
  const FrameTruth& truth = before.get<kTruth>();
  HandMatchInput in;
  in.before_points = before.get<kKeypoints>();
  in.after_points = after.get<kKeypoints>();
  in.matches = matches.pairs;
  in.before_labels = before.get<kLabels>().image;
  in.before_depth = before.get<kDepth>().image;
  in.link2_before = truth.link2;
  in.link2_after = after.get<kTruth>().link2;
  in.link2_length = (truth.tool.translation() - truth.link2.translation()).norm();
  const sim::PinholeCamera& c = metrics_.config().camera;  // the scene's intrinsics, the frame's pose
  in.camera = {c.fx, c.fy, c.cx, c.cy, c.width, c.height, truth.left_camera};
  std::vector<double> tolerances{metrics_.config().match_tolerance_px};  // the headline first, then at_px's
  const std::vector<double>& at = metrics_.matches().tolerances();
  tolerances.insert(tolerances.end(), at.begin(), at.end());
  const std::vector<HandMatchCounts> counts = evaluateHandMatching(in, tolerances);
  metrics_.matches().addCounts(matches.matcher, matches.id, counts.front(), {counts.begin() + 1, counts.end()});
}

}  // namespace evaluation
}  // namespace visual_collision_learning

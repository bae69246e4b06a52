// The only reader of ground_truth/: hands it and the observations as plain data to evaluation::RunEvaluator
// (joins, metrics), publishes body verdicts, writes metrics.json when the driver is done.
#include "evaluator_conversions.h"
#include "input_checks.h"
#include "jacobian_conversions.h"
#include "param_reader.h"
#include "reach_recorder.h"
#include "scene_params.h"

#include "visual_collision_learning/BodyObservation.h"
#include "visual_collision_learning/BodyVerdict.h"
#include "visual_collision_learning/CollisionState.h"
#include "visual_collision_learning/ExperimentStatus.h"
#include "visual_collision_learning/FeatureFrame.h"
#include "visual_collision_learning/FeatureMatches.h"
#include "visual_collision_learning/GroundTruthState.h"
#include "visual_collision_learning/JacobianPrediction.h"
#include "visual_collision_learning/MotorCommand.h"
#include "visual_collision_learning/StepResult.h"
#include "visual_collision_learning/evaluation/run_evaluator.h"

#include <cv_bridge/cv_bridge.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>
#include <std_msgs/String.h>

#include <memory>
#include <mutex>
#include <optional>

#include <sys/stat.h>

namespace visual_collision_learning {

class EvaluatorNodelet : public nodelet::Nodelet {
 private:
  void onInit() override;
  /// Every callback of this nodelet runs with mutex_ held. A message problemIfAny() refuses, or one that the
  /// callback throws on, is dropped with a throttled error: one bad message costs its own metrics only.
  template <typename M, typename F>
  void subscribe(const std::string& topic, std::uint32_t queue, F f) {
    subs_.push_back(getNodeHandle().subscribe<M>(topic, queue, [this, f, topic](const boost::shared_ptr<const M>& m) {
      const std::string problem = problemIfAny(*m);
      if (!problem.empty()) { NODELET_ERROR_THROTTLE(1.0, "%s: %s refused: %s", getName().c_str(), topic.c_str(), problem.c_str()); return; }
      std::lock_guard<std::mutex> lock(mutex_);
      try {
        f(*m, m);
      } catch (const std::exception& e) {
        NODELET_ERROR_THROTTLE(1.0, "%s: %s refused: %s", getName().c_str(), topic.c_str(), e.what());
      }
    }));
  }
  void onStatus(const ExperimentStatus& status);
  void writeMetrics();

  std::vector<ros::Subscriber> subs_;
  ros::Publisher written_pub_, verdict_pub_;

  // Processing state
  std::mutex mutex_;
  std::string results_dir_;
  std::unique_ptr<evaluation::RunEvaluator> evaluator_;
  std::unique_ptr<ReachRecorder> reach_;  // the planner's goals and results: reaching, avoidance
  JacobianGridConstPtr grid_;  // the latest batch grid, evaluated at the end
  ros::WallTime start_;
  ros::WallTimer write_timer_;
  bool written_ = false;
};

void EvaluatorNodelet::onInit() {
  try {
    ParamReader p = ParamReader::fromNodeHandle(getPrivateNodeHandle());
    evaluation::EvaluationConfig config;
    p.get("results_dir", results_dir_);
    if (results_dir_.empty()) throw ParamError(p.fullName("results_dir") + ": required (where metrics.json goes)");
    p.get("near_link_px", config.near_link_px);
    p.get("match_tolerance_px", config.match_tolerance_px);  // the evaluator's own: no matcher's radius
    p.get("match_tolerances_px", config.match_tolerances_px);
    p.get("primary_matcher", config.primary_matcher);
    p.get("body_source", config.learner_body);  // the learners' body: the Jacobian block follows it
    p.get("contact_distance", config.contact_distance_m);
    ParamReader scene = p.child("scene");  // ground truth: the evaluator may know the arm (and the noise:= run)
    config.setScene(readScene(scene));
    p.rejectUnknown();
    // Validates the config (a ConfigError names the key: "near_link_px: must be in (0, 200) px, got 300").
    evaluator_ = std::make_unique<evaluation::RunEvaluator>(config, [this](const auto& body, const auto& v) {
      verdict_pub_.publish(toVerdictMessage(body, v));
    });
  } catch (const std::exception& e) {
    NODELET_FATAL("invalid parameter %s", e.what());
    throw;
  }
  ::mkdir(results_dir_.c_str(), 0755);
  start_ = ros::WallTime::now();
  evaluator_->metrics().timing().setCores(usableCores());  // the SIFT floor's cap on workers
  written_pub_ = getNodeHandle().advertise<std_msgs::String>("evaluation/written", 1, true);
  verdict_pub_ = getNodeHandle().advertise<BodyVerdict>("evaluation/body", 50);
  subscribe<sensor_msgs::Image>("ground_truth/labels", 100, [this](const auto& m, const auto& ptr) {
    evaluator_->addLabels(stampOf(m.header.stamp), sharedImage(ptr, sensor_msgs::image_encodings::MONO8));
  });
  subscribe<sensor_msgs::Image>("stereo/depth/image_raw", 100, [this](const auto& m, const auto& ptr) {
    evaluator_->addDepth(stampOf(m.header.stamp), sharedImage(ptr, sensor_msgs::image_encodings::TYPE_32FC1));
  });
  subscribe<GroundTruthState>("ground_truth/state", 100, [this](const GroundTruthState& m, const auto&) {
    evaluator_->addTruth(stampOf(m.header.stamp), {m.id, poseFromMsg(m.link1_pose), poseFromMsg(m.link2_pose),
                                                   poseFromMsg(m.tool_pose), poseFromMsg(m.left_camera_pose),
                                                   m.obstacle_distances, m.blocked != 0});
  });
  subscribe<FeatureFrame>("features", 100, [this](const FeatureFrame& m, const auto&) {
    evaluator_->metrics().timing().addFrame(frameTiming(m));
    std::vector<cv::Point2f> keypoints;
    for (const Keypoint& k : m.keypoints) keypoints.emplace_back(k.x, k.y);
    evaluator_->addKeypoints(stampOf(m.header.stamp), keypoints);
  });
  subscribe<BodyObservation>("body", 500, [this](const BodyObservation& m, const auto&) {
    evaluator_->addPrimaryBody(bodyInput(m));
  });
  subscribe<BodyObservation>("body_detector/compare", 500, [this](const BodyObservation& m, const auto&) {
    evaluator_->addBody(bodyInput(m));  // other matchers, judged beside the primary one
  });
  subscribe<BodyObservation>("body/tracked", 500, [this](const BodyObservation& m, const auto&) {
    evaluator_->addTrackedBody(bodyInput(m));  // the tracked point: body_tracking, beside the cluster's
  });
  subscribe<FeatureMatches>("body_detector/matches", 50, [this](const FeatureMatches& m, const auto&) {
    evaluation::MatchesInput in{stampOf(m.header.stamp), stampOf(m.before_stamp), m.id, m.matcher, {}};
    for (std::size_t i = 0; i < m.before_indices.size() && i < m.after_indices.size(); ++i) {
      in.pairs.emplace_back(static_cast<int>(m.before_indices[i]), static_cast<int>(m.after_indices[i]));
    }
    evaluator_->addMatches(in);
  });
  subscribe<StepResult>("arm/step", 500, [this](const StepResult& m, const auto&) {
    evaluator_->addStep({m.id, vec2(m.q_before), vec2(m.q_after)});
  });
  subscribe<JacobianPrediction>("jacobian_estimator/predictions", 500, [this](const JacobianPrediction& m, const auto&) {
    evaluator_->metrics().jacobian().addPrediction(m.id, {vec2(m.dx_observed), vec2(m.dx_batch), vec2(m.dx_online)});
  });
  subscribe<CollisionState>("collision_state", 500, [this](const CollisionState& m, const auto&) {
    evaluator_->metrics().addCollisionVerdicts(m.id, m.recognizer_names, {m.recognizer_collision.begin(),
                                                                          m.recognizer_collision.end()});
  });
  subscribe<MotorCommand>("arm/command", 500, [this](const MotorCommand& m, const auto&) {
    evaluator_->metrics().timing().addCommand(commandTiming(m, ros::Time::now()));  // closed-loop step latency
  });
  subscribe<JacobianGrid>("jacobian_grid", 2, [this](const auto&, const auto& ptr) { grid_ = ptr; });
  subscribe<ExperimentStatus>("experiment/status", 1000, [this](const auto& m, const auto&) { onStatus(m); });
  reach_ = std::make_unique<ReachRecorder>(getNodeHandle(), mutex_, evaluator_->metrics(), results_dir_,
                                           [this] { return evaluator_->metrics().run().phase(); });
  NODELET_INFO("evaluator ready: results in %s", results_dir_.c_str());
}

void EvaluatorNodelet::onStatus(const ExperimentStatus& s) {
  evaluation::ExperimentMetrics& metrics = evaluator_->metrics();
  metrics.run().update(s.seed, s.phase, s.phases);
  if (s.phase_done) {
    metrics.timing().addPhase(s.phase, s.phase_wall_s, static_cast<int>(s.commands), stampOf(s.header.stamp));
  }
  if (s.probe_id != 0) metrics.addProbe(s.phase, s.probe_id);
  if (s.probe_id != 0 && s.phase == evaluation::kBodyAcquisitionPhase && metrics.bodies().probes() % 10 == 0) {
    NODELET_INFO("[evaluator] %s %u/%u: %s", s.phase.c_str(), s.index, s.total,
                 metrics.bodyAcquisitionProgress().c_str());
  }
  if (s.experiment_done && !written_) {
    written_ = true;
    // Let the last observations of the run arrive and be judged before writing.
    write_timer_ = getNodeHandle().createWallTimer(ros::WallDuration(1.5), [this](const ros::WallTimerEvent&) {
      std::lock_guard<std::mutex> lock(mutex_);
      writeMetrics();
    }, true);
  }
}

void EvaluatorNodelet::writeMetrics() {
  std::optional<jacobian::JacobianGrid> grid;
  try {
    if (grid_) grid = fromMessage(*grid_);
  } catch (const std::exception& e) {
    NODELET_ERROR("jacobian_grid not evaluated: %s", e.what());
  }
  if (evaluator_->unjudged() > 0) NODELET_WARN("%zu judgements never met their ground truth", evaluator_->unjudged());
  const std::string path = results_dir_ + "/metrics.json";
  try {
    evaluator_->metrics().write(path, grid ? &*grid : nullptr, (ros::WallTime::now() - start_).toSec());
    NODELET_INFO("wrote %s", path.c_str());
    std_msgs::StringPtr done = boost::make_shared<std_msgs::String>();
    done->data = path;
    written_pub_.publish(std_msgs::StringConstPtr(done));
  } catch (const std::exception& e) {
    NODELET_ERROR("%s", e.what());
  }
}

}  // namespace visual_collision_learning

PLUGINLIB_EXPORT_CLASS(visual_collision_learning::EvaluatorNodelet, nodelet::Nodelet)

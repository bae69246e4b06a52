// Body detection (paper §3.1, vision::BodyProbeDetector): matches the features before and after each small
// command, clusters [v; p] by mean shift, publishes the cluster that moved most; keeps the noise features
// (vision::NoiseFeatureCollector). Reads features and arm/step only: it works on a real arm's camera too.
#include "feature_conversions.h"
#include "input_checks.h"
#include "live_params.h"
#include "param_reader.h"
#include "step_feed.h"

#include "visual_collision_learning/BodyDetectorLiveConfig.h"
#include "visual_collision_learning/ExperimentStatus.h"
#include "visual_collision_learning/vision/body_probe_detector.h"
#include "visual_collision_learning/vision/command_frame_pairer.h"
#include "visual_collision_learning/vision/debug_drawer.h"
#include "visual_collision_learning/vision/noise_feature_collector.h"

#include <cv_bridge/cv_bridge.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>

#include <algorithm>
#include <map>
#include <memory>
#include <mutex>

namespace visual_collision_learning {
namespace {

/// A FeatureFrame message with its core conversion, made once when the frame arrives.
struct Frame {
  FeatureFrameConstPtr msg;
  vision::FeatureSet features;
};

}  // namespace
class BodyDetectorNodelet : public nodelet::Nodelet {
 public:
  ~BodyDetectorNodelet() override { saveNoiseStore(); }

 private:
  void onInit() override;
  void process();
  void publishDebugImage(const vision::CommandFramePairer<Frame>::Pair& pair, const vision::BodyResult& body);
  void saveNoiseStore();

  ros::Subscriber features_sub_, image_sub_, status_sub_;
  ros::Publisher body_pub_, compare_pub_, matches_pub_, debug_pub_;

  // Processing state
  std::mutex mutex_;
  std::unique_ptr<vision::CommandFramePairer<Frame>> pairer_;
  std::unique_ptr<StepFeed<vision::CommandFramePairer<Frame>>> steps_;
  std::unique_ptr<vision::BodyProbeDetector> detector_;  // the configured matcher, and others measured beside it
  std::unique_ptr<vision::NoiseFeatureCollector> noise_;
  std::map<std::int64_t, sensor_msgs::ImageConstPtr> images_;  // for the debug image only
  // The compared matchers are scored on body acquisition's probes: elsewhere they would only take SIFT's cores.
  std::vector<std::string> compare_phases_;
  bool comparing_ = true;
  std::unique_ptr<LiveParams<BodyDetectorLiveConfig>> live_;  // matcher and mean shift, tuned live
};

void BodyDetectorNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  vision::BodyProbeDetectorConfig config;
  const vision::BodyDetectorConfig& primary = config.primary;
  vision::NoiseFeatureCollectorConfig noise;
  double stamp_tolerance = 0.0, joint_tolerance = 1e-6;
  std::string load_path;
  try {
    ParamReader p = ParamReader::fromNodeHandle(pnh);
    config = readBodyProbeDetectorConfig(p);
    p.get("compare_in_phases", compare_phases_);
    p.get("stamp_tolerance", stamp_tolerance);
    p.get("joint_tolerance", joint_tolerance);
    if (!(stamp_tolerance >= 0 && stamp_tolerance < 10)) throw ParamError(p.fullName("stamp_tolerance") + ": must be in [0, 10) s");
    if (!(joint_tolerance >= 0 && joint_tolerance < 0.1)) throw ParamError(p.fullName("joint_tolerance") + ": must be in [0, 0.1) rad");
    noise = readNoiseCollectorConfig(p);
    p.get("load_noise_store", load_path);
    p.ignore("live");  // LiveParams' own copies
    p.rejectUnknown();
    detector_ = std::make_unique<vision::BodyProbeDetector>(config);
    noise_ = std::make_unique<vision::NoiseFeatureCollector>(noise);
  } catch (const std::exception& e) {
    NODELET_FATAL("invalid parameter %s", e.what());
    throw;
  }
  try {  // a file that fails to load is never overwritten (NoiseFeatureCollector::load); the store starts empty
    if (!load_path.empty()) noise_->load(load_path);
    if (!load_path.empty()) NODELET_INFO("loaded %zu noise features from %s", noise_->store().size(), load_path.c_str());
  } catch (const std::exception& e) {
    NODELET_ERROR("%s; starting with an empty noise store", e.what());
  }
  pairer_ = std::make_unique<vision::CommandFramePairer<Frame>>(static_cast<std::int64_t>(stamp_tolerance * 1e9),
                                                                 joint_tolerance);
  live_ = std::make_unique<LiveParams<BodyDetectorLiveConfig>>(pnh, [this, &pnh] {
    ParamReader p = ParamReader::fromNodeHandle(pnh);
    auto detector = std::make_unique<vision::BodyProbeDetector>(readBodyProbeDetectorConfig(p));
    std::lock_guard<std::mutex> lock(mutex_);
    detector_ = std::move(detector);
  });

  body_pub_ = nh.advertise<BodyObservation>("body", 20);
  compare_pub_ = pnh.advertise<BodyObservation>("compare", 20);
  matches_pub_ = pnh.advertise<FeatureMatches>("matches", 20);
  debug_pub_ = pnh.advertise<sensor_msgs::Image>("debug_image", 2);
  features_sub_ = nh.subscribe<FeatureFrame>("features", 30, [this](const FeatureFrameConstPtr& msg) {
    auto frame = std::make_shared<Frame>();
    frame->msg = msg;
    try {
      frame->features = fromMessage(*msg);
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(1.0, "%s: features refused: %s", getName().c_str(), e.what());
      return;  // the detector reports the gap when the step arrives
    }
    std::lock_guard<std::mutex> lock(mutex_);
    pairer_->addFrame(static_cast<std::int64_t>(msg->header.stamp.toNSec()), frame);
    process();
  });
  steps_ = std::make_unique<StepFeed<vision::CommandFramePairer<Frame>>>(nh, getName(), mutex_, *pairer_, [this] { process(); });
  // The noise store is written once per phase (and when unloaded), not after every body.
  status_sub_ = nh.subscribe<ExperimentStatus>("experiment/status", 1000, [this](const ExperimentStatusConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (m->phase_done || m->experiment_done) saveNoiseStore();
    // Before the first status (warm-up, or no driver at all) and in the phases listed: compare.
    comparing_ = compare_phases_.empty() || m->experiment_done ||
                 std::find(compare_phases_.begin(), compare_phases_.end(), m->phase) != compare_phases_.end();
  });
  image_sub_ = nh.subscribe<sensor_msgs::Image>("stereo/left/image_raw", 4, [this](const sensor_msgs::ImageConstPtr& msg) {
    if (debug_pub_.getNumSubscribers() == 0) return;  // the image is kept only to draw on
    const std::string problem = imageProblem(*msg, nullptr);
    if (!problem.empty()) { NODELET_ERROR_THROTTLE(1.0, "%s: stereo/left/image_raw refused: %s", getName().c_str(), problem.c_str()); return; }
    std::lock_guard<std::mutex> lock(mutex_);
    images_[msg->header.stamp.toNSec()] = msg;
    while (images_.size() > 8) images_.erase(images_.begin());
  });
  NODELET_INFO("body detector ready: matcher %s (+%zu compared), mean shift h_v %.1f px, h_p %.1f px",
               vision::toString(primary.matching.strategy).c_str(), config.compare.size(),
               primary.mean_shift.displacement_bandwidth_px, primary.mean_shift.position_bandwidth_px);
}

void BodyDetectorNodelet::process() {
  for (const auto& d : pairer_->takeDropped()) NODELET_WARN_THROTTLE(1.0, "step %u not paired: %s", d.step.id, d.reason.c_str());
  for (const auto& pair : pairer_->takePairs()) {
    // Only small commands are body probes; repositioning moves change the view too much.
    if (!detector_->isProbe(pair.step)) continue;
    for (std::size_t k = 0; k < (comparing_ ? detector_->detectorCount() : 1); ++k) {
      const vision::ProbeDetection detection = detector_->detect(k, pair.before->features, pair.after->features);
      BodyObservationPtr msg = boost::make_shared<BodyObservation>();
      msg->header = pair.after->msg->header;
      msg->id = pair.step.id;
      toMessage(detection, *msg);
      (k == 0 ? body_pub_ : compare_pub_).publish(BodyObservationConstPtr(msg));
      if (matches_pub_.getNumSubscribers() > 0) {
        matches_pub_.publish(FeatureMatchesConstPtr(
            toMatchesMessage(detection, pair.after->msg->header, pair.step.id, pair.before_stamp_ns)));
      }
      if (k != 0) continue;
      // The paper's noise features: keypoints that failed to match while the arm moved freely (Fig. 2).
      if (noise_->add(pair.after->features, detection.body)) saveNoiseStore();
      if (debug_pub_.getNumSubscribers() > 0) publishDebugImage(pair, detection.body);
      if (!detection.body.found) NODELET_DEBUG("command %u: no body: %s", pair.step.id, detection.body.reason.c_str());
    }
  }
}

void BodyDetectorNodelet::publishDebugImage(const vision::CommandFramePairer<Frame>::Pair& pair,
                                            const vision::BodyResult& body) {
  auto image = images_.find(pair.step.stamp_ns);
  if (image == images_.end()) return;
  try {
    cv_bridge::CvImageConstPtr cv = cv_bridge::toCvShare(image->second, sensor_msgs::image_encodings::RGB8);
    const std::vector<bool> matched = vision::matchedAfterFlags(pair.after->features.size(), body);
    cv_bridge::CvImage out(image->second->header, sensor_msgs::image_encodings::RGB8,
                           vision::drawBodyDebugImage(cv->image, pair.after->features, matched, body));
    debug_pub_.publish(out.toImageMsg());
  } catch (const std::exception& e) {
    NODELET_ERROR_THROTTLE(1.0, "debug image: %s", e.what());
  }
}

void BodyDetectorNodelet::saveNoiseStore() {
  if (!noise_) return;
  try {
    noise_->save();
  } catch (const std::exception& e) {
    NODELET_ERROR("cannot save the noise store: %s", e.what());
  }
}

}  // namespace visual_collision_learning

PLUGINLIB_EXPORT_CLASS(visual_collision_learning::BodyDetectorNodelet, nodelet::Nodelet)

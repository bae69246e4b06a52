// Body detection (paper §3.1): pairs the features before and after each small command, matches them,
// clusters [v; p] with mean shift and publishes the cluster that moved most as the body. Reads only
// `features` and `arm/step`, so it works on a real arm's camera as well as on the simulator.
#include "feature_conversions.h"
#include "param_reader.h"

#include "visual_collision_learning/BodyObservation.h"
#include "visual_collision_learning/FeatureFrame.h"
#include "visual_collision_learning/FeatureMatches.h"
#include "visual_collision_learning/StepResult.h"
#include "visual_collision_learning/vision/body_detector.h"
#include "visual_collision_learning/vision/command_frame_pairer.h"
#include "visual_collision_learning/vision/debug_drawer.h"
#include "visual_collision_learning/vision/noise_feature_store.h"

#include <cv_bridge/cv_bridge.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>

#include <chrono>
#include <cmath>
#include <filesystem>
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

vision::MatchParams readMatchParams(ParamReader& p, vision::MatchParams m) {
  std::string strategy = vision::toString(m.strategy);
  p.get("strategy", strategy);
  m.strategy = vision::parseMatchStrategy(strategy);
  p.get("ratio", m.ratio);
  p.get("search_radius_px", m.search_radius_px);
  p.get("max_displacement_px", m.max_displacement_px);
  p.get("consistency_check", m.consistency_check);
  p.get("consistency_radius_px", m.consistency_radius_px);
  p.get("consistency_min_neighbours", m.consistency_min_neighbours);
  p.get("consistency_tolerance_px", m.consistency_tolerance_px);
  p.get("guided", m.guided);
  p.get("guided_neighbourhood_px", m.guided_neighbourhood_px);
  p.get("guided_min_neighbours", m.guided_min_neighbours);
  p.get("guided_radius_px", m.guided_radius_px);
  p.get("guided_max_distance", m.guided_max_distance);
  p.rejectUnknown();
  return m;
}

}  // namespace

class BodyDetectorNodelet : public nodelet::Nodelet {
 public:
  ~BodyDetectorNodelet() override { saveNoiseStore(); }

 private:
  void onInit() override;
  void onFeatures(const FeatureFrameConstPtr& msg);
  void onImage(const sensor_msgs::ImageConstPtr& msg);
  void onStep(const StepResultConstPtr& msg);
  void process();
  void publishBody(const vision::CommandFramePairer<Frame>::Pair& pair, const vision::BodyDetector& detector,
                   const ros::Publisher& body_pub, bool primary);
  void saveNoiseStore();

  // Subscriptions
  ros::Subscriber features_sub_, step_sub_, image_sub_;

  // Publications
  ros::Publisher body_pub_, compare_pub_, matches_pub_, debug_pub_;

  // Processing state
  std::mutex mutex_;
  std::unique_ptr<vision::CommandFramePairer<Frame>> pairer_;
  std::unique_ptr<vision::BodyDetector> detector_;
  std::vector<std::unique_ptr<vision::BodyDetector>> compare_;  // other matchers, measured in the same run
  vision::NoiseFeatureStore noise_store_;
  std::string noise_store_path_;
  bool noise_store_writable_ = true;
  int save_every_ = 20;
  int observations_ = 0;
  double max_joint_step_ = 0.35;
  std::map<std::int64_t, sensor_msgs::ImageConstPtr> images_;  // for the debug image only
};

void BodyDetectorNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  vision::BodyDetectorConfig config;
  std::vector<vision::BodyDetectorConfig> compare_configs;
  double stamp_tolerance = 0.0, joint_tolerance = 1e-6;
  std::string load_path;
  try {
    ParamReader p = ParamReader::fromNodeHandle(pnh);
    ParamReader matching = p.child("matching");
    config.matching = readMatchParams(matching, config.matching);
    ParamReader ms = p.child("mean_shift");
    std::string kernel = config.mean_shift.kernel == vision::MeanShiftKernel::kFlat ? "flat" : "gaussian";
    ms.get("kernel", kernel);
    if (kernel != "flat" && kernel != "gaussian") throw ParamError(ms.fullName("kernel") + ": must be flat or gaussian");
    config.mean_shift.kernel = kernel == "flat" ? vision::MeanShiftKernel::kFlat : vision::MeanShiftKernel::kGaussian;
    ms.get("displacement_bandwidth_px", config.mean_shift.displacement_bandwidth_px);
    ms.get("position_bandwidth_px", config.mean_shift.position_bandwidth_px);
    ms.get("gaussian_support", config.mean_shift.gaussian_support);
    ms.get("max_iterations", config.mean_shift.max_iterations);
    ms.get("convergence_tolerance", config.mean_shift.convergence_tolerance);
    ms.get("merge_distance", config.mean_shift.merge_distance);
    ms.rejectUnknown();
    p.get("min_cluster_size", config.min_cluster_size);
    p.get("min_motion_px", config.min_motion_px);
    p.get("motion_gate_px", config.motion_gate_px);
    config.validate();
    std::vector<ParamReader> others = p.list("compare_matchers");
    for (ParamReader& other : others) {
      vision::BodyDetectorConfig c = config;
      c.matching = readMatchParams(other, vision::MatchParams());  // the defaults, not the main matcher's
      c.validate();
      compare_configs.push_back(c);
    }
    p.get("stamp_tolerance", stamp_tolerance);
    p.get("joint_tolerance", joint_tolerance);
    p.get("max_joint_step", max_joint_step_);
    if (!(stamp_tolerance >= 0 && stamp_tolerance < 10)) throw ParamError(p.fullName("stamp_tolerance") + ": must be in [0, 10) s");
    if (!(joint_tolerance >= 0 && joint_tolerance < 0.1)) throw ParamError(p.fullName("joint_tolerance") + ": must be in [0, 0.1) rad");
    if (!(max_joint_step_ > 0 && max_joint_step_ <= M_PI)) throw ParamError(p.fullName("max_joint_step") + ": must be in (0, pi] rad");
    p.get("noise_store_path", noise_store_path_);
    p.get("load_noise_store", load_path);
    p.get("save_every", save_every_);
    if (save_every_ < 1) throw ParamError(p.fullName("save_every") + ": must be >= 1");
    p.rejectUnknown();
  } catch (const std::exception& e) {
    NODELET_FATAL("invalid parameter %s", e.what());
    throw;
  }
  if (!load_path.empty()) {
    try {
      noise_store_ = vision::NoiseFeatureStore::load(load_path);
      NODELET_INFO("loaded %zu noise features from %s", noise_store_.size(), load_path.c_str());
    } catch (const std::exception& e) {
      // Keep running with an empty store, and never overwrite the file that failed to load.
      NODELET_ERROR("%s; starting with an empty noise store", e.what());
      if (noise_store_path_ == load_path) noise_store_writable_ = false;
    }
  }
  detector_ = std::make_unique<vision::BodyDetector>(config);
  for (const auto& c : compare_configs) compare_.push_back(std::make_unique<vision::BodyDetector>(c));
  pairer_ = std::make_unique<vision::CommandFramePairer<Frame>>(static_cast<std::int64_t>(stamp_tolerance * 1e9),
                                                                 joint_tolerance);

  body_pub_ = nh.advertise<BodyObservation>("body", 20);
  compare_pub_ = pnh.advertise<BodyObservation>("compare", 20);
  matches_pub_ = pnh.advertise<FeatureMatches>("matches", 20);
  debug_pub_ = pnh.advertise<sensor_msgs::Image>("debug_image", 2);
  features_sub_ = nh.subscribe("features", 10, &BodyDetectorNodelet::onFeatures, this);
  step_sub_ = nh.subscribe("arm/step", 50, &BodyDetectorNodelet::onStep, this);
  image_sub_ = nh.subscribe("stereo/left/image_raw", 4, &BodyDetectorNodelet::onImage, this);
  NODELET_INFO("body detector ready: matcher %s (+%zu compared), mean shift h_v %.1f px, h_p %.1f px",
               vision::toString(config.matching.strategy).c_str(), compare_.size(),
               config.mean_shift.displacement_bandwidth_px, config.mean_shift.position_bandwidth_px);
}

void BodyDetectorNodelet::onImage(const sensor_msgs::ImageConstPtr& msg) {
  if (debug_pub_.getNumSubscribers() == 0) return;  // the image is kept only to draw on
  std::lock_guard<std::mutex> lock(mutex_);
  images_[msg->header.stamp.toNSec()] = msg;
  while (images_.size() > 8) images_.erase(images_.begin());
}

void BodyDetectorNodelet::onFeatures(const FeatureFrameConstPtr& msg) {
  auto frame = std::make_shared<Frame>();
  frame->msg = msg;
  try {
    frame->features = fromMessage(*msg);
  } catch (const std::exception& e) {
    NODELET_ERROR_THROTTLE(1.0, "bad FeatureFrame: %s", e.what());
    return;  // the detector reports the gap when the step arrives
  }
  std::lock_guard<std::mutex> lock(mutex_);
  pairer_->addFrame(static_cast<std::int64_t>(msg->header.stamp.toNSec()), frame);
  process();
}

void BodyDetectorNodelet::onStep(const StepResultConstPtr& msg) {
  vision::StepInfo step;
  step.id = msg->id;
  step.stamp_ns = static_cast<std::int64_t>(msg->header.stamp.toNSec());
  step.accepted = msg->accepted && msg->q_before.size() == 2 && msg->q_after.size() == 2;
  if (step.accepted) {
    step.q_before = Eigen::Vector2d(msg->q_before[0], msg->q_before[1]);
    step.q_after = Eigen::Vector2d(msg->q_after[0], msg->q_after[1]);
    // A real arm's driver may not report the commanded displacement: then the motion seen stands for it.
    step.dq_commanded = msg->dq_commanded.size() == 2 ? Eigen::Vector2d(msg->dq_commanded[0], msg->dq_commanded[1])
                                                      : Eigen::Vector2d(step.q_after - step.q_before);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  pairer_->addStep(step);
  process();
}

void BodyDetectorNodelet::process() {
  for (const auto& d : pairer_->takeDropped()) NODELET_DEBUG("step %u not paired: %s", d.step.id, d.reason.c_str());
  for (const auto& pair : pairer_->takePairs()) {
    // Only small commands are body probes; repositioning moves change the view too much.
    if (pair.step.dq_commanded.cwiseAbs().maxCoeff() > max_joint_step_) continue;
    publishBody(pair, *detector_, body_pub_, true);
    for (const auto& other : compare_) publishBody(pair, *other, compare_pub_, false);
  }
}

void BodyDetectorNodelet::publishBody(const vision::CommandFramePairer<Frame>::Pair& pair, const vision::BodyDetector& detector,
                                      const ros::Publisher& body_pub, bool primary) {
  const auto start = std::chrono::steady_clock::now();
  const vision::BodyResult body = detector.detect(pair.before->features, pair.after->features);
  const double elapsed_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const std::string matcher = vision::toString(detector.config().matching.strategy);
  BodyObservationPtr msg = boost::make_shared<BodyObservation>();
  msg->header = pair.after->msg->header;
  msg->id = pair.step.id;
  toMessage(body, *msg);
  msg->matcher = matcher;
  msg->processing_ms = elapsed_ms;
  body_pub.publish(BodyObservationConstPtr(msg));

  if (matches_pub_.getNumSubscribers() > 0) {
    FeatureMatchesPtr m = boost::make_shared<FeatureMatches>();
    m->header = pair.after->msg->header;
    m->id = pair.step.id;
    m->matcher = matcher;
    m->before_stamp.fromNSec(static_cast<std::uint64_t>(pair.before_stamp_ns));
    for (const vision::Match& match : body.matches) {
      m->before_indices.push_back(static_cast<std::uint32_t>(match.before));
      m->after_indices.push_back(static_cast<std::uint32_t>(match.after));
    }
    matches_pub_.publish(FeatureMatchesConstPtr(m));
  }
  if (!primary) return;

  // The paper's noise features: keypoints that failed to match while the arm moved freely (Fig. 2).
  if (body.found) {
    noise_store_.add(pair.after->features, body.unmatched_after_indices);
    if (++observations_ % save_every_ == 0) saveNoiseStore();
  }
  if (debug_pub_.getNumSubscribers() > 0) {
    auto image = images_.find(pair.step.stamp_ns);
    if (image != images_.end()) {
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
  }
  if (!body.found) NODELET_DEBUG("command %u: no body: %s", pair.step.id, body.reason.c_str());
}

void BodyDetectorNodelet::saveNoiseStore() {
  if (noise_store_path_.empty() || !noise_store_writable_ || noise_store_.empty()) return;
  try {
    const std::filesystem::path parent = std::filesystem::path(noise_store_path_).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    noise_store_.save(noise_store_path_);
  } catch (const std::exception& e) {
    NODELET_ERROR("cannot save the noise store: %s", e.what());
  }
}

}  // namespace visual_collision_learning

PLUGINLIB_EXPORT_CLASS(visual_collision_learning::BodyDetectorNodelet, nodelet::Nodelet)

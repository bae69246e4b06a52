// Body tracking (beyond the paper, its Sec. 4.5 failure 1): learns vision::BodyModel, one rigid part of the arm,
// from the body clusters of body acquisition (`body` members in their `features` frame) and from then on
// publishes that part's reference point for every command on `body/tracked`, found in each frame by voting.
// Reads features, body, arm/step and experiment/status only: it works on a real arm's camera too.
#include "body_tracking_conversions.h"
#include "feature_conversions.h"
#include "input_checks.h"
#include "step_feed.h"

#include "visual_collision_learning/ExperimentStatus.h"
#include "visual_collision_learning/common/message_join.h"
#include "visual_collision_learning/vision/command_frame_pairer.h"

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

#include <chrono>
#include <memory>
#include <mutex>
#include <optional>

namespace visual_collision_learning {
namespace {

/// A frame's features and the header of the image they came from.
struct Frame {
  std_msgs::Header header;
  vision::FeatureSet features;
};
using FramePtr = std::shared_ptr<const Frame>;

}  // namespace

class BodyTrackerNodelet : public nodelet::Nodelet {
 private:
  void onInit() override;
  void track();
  void buildModel();
  /// Drops the model if `frames` are of another size than its images (another camera); its file stays as it is.
  void dropModelIfFor(const cv::Size& frames);

  ros::Subscriber features_sub_, body_sub_, status_sub_;
  ros::Publisher tracked_pub_;
  std::mutex mutex_;
  std::string model_path_, load_path_, learn_phase_;
  cv::Size camera_size_;  // of the latest frame: the size of the images a learnt model is for
  std::string model_error_;  // why there is no model (not built, dropped); every command is then answered with it
  std::unique_ptr<vision::BodyModelLearner> learner_;
  std::optional<vision::BodyTracker> tracker_;  // empty until a model is learnt or loaded
  std::unique_ptr<vision::CommandFramePairer<Frame>> pairer_;
  std::unique_ptr<StepFeed<vision::CommandFramePairer<Frame>>> steps_;
  // Training: a body cluster waits for its frame's features (or they for it), joined by stamp.
  std::unique_ptr<KeyedJoin<std::int64_t, FramePtr, BodyObservationConstPtr>> training_;
};

void BodyTrackerNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  double stamp_tolerance = 0.0, joint_tolerance = 1e-6;
  vision::BodyLocalizationParams localization;
  try {
    ParamReader p = ParamReader::fromNodeHandle(pnh);
    localization = readBodyLocalizationParams(p.child("localization"));
    learner_ = std::make_unique<vision::BodyModelLearner>(readBodyModelLearnerConfig(p.child("learner"), localization));
    learn_phase_ = "body_acquisition";
    p.get("learn_phase", learn_phase_);
    if (learn_phase_.empty()) throw ParamError(p.fullName("learn_phase") + ": must name the phase whose bodies train the model");
    p.get("stamp_tolerance", stamp_tolerance);
    p.get("joint_tolerance", joint_tolerance);
    if (!(stamp_tolerance >= 0 && stamp_tolerance < 10)) throw ParamError(p.fullName("stamp_tolerance") + ": must be in [0, 10) s");
    if (!(joint_tolerance >= 0 && joint_tolerance < 0.1)) throw ParamError(p.fullName("joint_tolerance") + ": must be in [0, 0.1) rad");
    p.get("model_path", model_path_);
    p.get("load_model", load_path_);
    p.rejectUnknown();
  } catch (const std::exception& e) {
    NODELET_FATAL("invalid parameter %s", e.what());
    throw;
  }
  if (!load_path_.empty()) {
    try {
      tracker_.emplace(vision::BodyModel::load(load_path_, localization));
      NODELET_INFO("loaded the body model %s: %zu features", load_path_.c_str(), tracker_->model().size());
    } catch (const std::exception& e) {
      // The file stays as it is, never overwritten by the model learnt again from this run's body acquisition.
      if (model_path_ == load_path_) model_path_.clear();
      NODELET_ERROR("%s; learning the body model from body acquisition%s", e.what(),
                    model_path_.empty() ? " (not saved)" : (" into " + model_path_).c_str());
    }
  }
  pairer_ = std::make_unique<vision::CommandFramePairer<Frame>>(static_cast<std::int64_t>(stamp_tolerance * 1e9), joint_tolerance);
  training_ = std::make_unique<KeyedJoin<std::int64_t, FramePtr, BodyObservationConstPtr>>(
      32, JoinRetention::kRelease, [this](std::int64_t, const auto& r) {
        const BodyObservation& body = *r.template get<1>();
        try {
          learner_->add(r.template get<0>()->features, std::vector<int>(body.members.begin(), body.members.end()));
        } catch (const std::exception& e) {
          NODELET_ERROR_THROTTLE(1.0, "body %u not used for the body model: %s", body.id, e.what());
        }
      });
  tracked_pub_ = nh.advertise<BodyObservation>("body/tracked", 50);
  features_sub_ = nh.subscribe<FeatureFrame>("features", 30, [this](const FeatureFrameConstPtr& msg) {
    auto frame = std::make_shared<Frame>();
    frame->header = msg->header;
    try {
      frame->features = fromMessage(*msg);
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(1.0, "%s: features refused: %s", getName().c_str(), e.what());
      return;
    }
    const auto stamp = static_cast<std::int64_t>(msg->header.stamp.toNSec());
    const cv::Size size(static_cast<int>(msg->image_width), static_cast<int>(msg->image_height));
    std::lock_guard<std::mutex> lock(mutex_);
    if (tracker_) dropModelIfFor(size);
    if (size.width > 0 && size.height > 0) camera_size_ = size;
    if (!tracker_) training_->put<0>(stamp, frame);
    pairer_->addFrame(stamp, frame);
    track();
  });
  steps_ = std::make_unique<StepFeed<vision::CommandFramePairer<Frame>>>(nh, getName(), mutex_, *pairer_, [this] { track(); });
  body_sub_ = nh.subscribe<BodyObservation>("body", 50, refusingBad<BodyObservation>(getName(), "body", [this](const BodyObservationConstPtr& msg) {
    if (!msg->found) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (!tracker_) training_->put<1>(static_cast<std::int64_t>(msg->header.stamp.toNSec()), msg);
  }));
  status_sub_ = nh.subscribe<ExperimentStatus>("experiment/status", 1000, [this](const ExperimentStatusConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (m->phase == learn_phase_ && m->phase_done && !tracker_) buildModel();
  });
  NODELET_INFO("body tracker ready: %s", tracker_ ? "model loaded, tracking" :
               ("learning the body model from the bodies of phase " + learn_phase_).c_str());
}

void BodyTrackerNodelet::buildModel() {
  vision::BodyModelReport report;
  try {
    vision::BodyModel model = learner_->build(&report);
    NODELET_INFO("[body_tracker] body model: %d features of one part, seen in %d of %d body observations; reference "
                 "(%.1f, %.1f) px in frame %d",
                 report.entries, report.aligned, report.frames, model.reference().x, model.reference().y, report.seed);
    model.setImageSize(camera_size_);
    if (!model_path_.empty()) {
      try {
        saveBodyModel(model, model_path_);
      } catch (const std::exception& e) {
        NODELET_ERROR("cannot save the body model: %s", e.what());
      }
    }
    tracker_.emplace(std::move(model));
    learner_->clear();
  } catch (const std::exception& e) {
    model_error_ = e.what();
    NODELET_ERROR("[body_tracker] %s; body/tracked reports every command as not found", e.what());
  }
}

void BodyTrackerNodelet::dropModelIfFor(const cv::Size& frames) {
  const std::string why = tracker_->model().imageSizeMismatch(frames);
  if (why.empty()) return;
  NODELET_ERROR("body model %s: %s; not found until another is learnt", load_path_.empty() ? "of this run" : load_path_.c_str(), why.c_str());
  if (model_path_ == load_path_) model_path_.clear();  // never overwrite the file of another camera
  tracker_.reset();
  model_error_ = why;
}

void BodyTrackerNodelet::track() {
  // Every command gets an answer: one that could not be paired is not found, with the reason (a waiter moves on).
  for (const auto& d : pairer_->takeDropped()) {
    if (!tracker_ && model_error_.empty()) continue;
    BodyObservationPtr msg = boost::make_shared<BodyObservation>();
    msg->header.stamp.fromNSec(static_cast<std::uint64_t>(d.step.stamp_ns));
    msg->id = d.step.id;
    toMessage(vision::TrackedBody{}, 0.0, *msg);
    msg->reason = "not paired with its frames: " + d.reason;
    tracked_pub_.publish(BodyObservationConstPtr(msg));
  }
  for (const auto& pair : pairer_->takePairs()) {
    if (!tracker_ && model_error_.empty()) continue;  // nothing to track with yet
    const auto start = std::chrono::steady_clock::now();
    vision::TrackedBody body;
    body.reason = "no body model: " + model_error_;
    const auto after_stamp = static_cast<std::int64_t>(pair.after->header.stamp.toNSec());
    if (tracker_) body = tracker_->track(pair.before_stamp_ns, pair.before->features, after_stamp, pair.after->features);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    BodyObservationPtr msg = boost::make_shared<BodyObservation>();
    msg->header = pair.after->header;
    msg->id = pair.step.id;
    toMessage(body, ms, *msg);
    tracked_pub_.publish(BodyObservationConstPtr(msg));
    if (!body.found) NODELET_DEBUG("command %u: no tracked body: %s", pair.step.id, body.reason.c_str());
  }
}

}  // namespace visual_collision_learning

PLUGINLIB_EXPORT_CLASS(visual_collision_learning::BodyTrackerNodelet, nodelet::Nodelet)

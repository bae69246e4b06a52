// The collision learner (paper Sec. 3.3): for every command, the state-transition models' predictions of the
// body against what was seen, the responsible model, and, when the static model takes over, the features
// that emerged, memorised; every image is searched for memorised features, and for the body where pushes were
// blocked against the obstacle (the geometric recogniser, from depth). It reads features, steps, the body
// (`body/tracked` by default), the Jacobian grid and the camera's depth only: a real arm's topics too.
#include "body_tracking_conversions.h"  // readBodyTopic, and the ParamReader
#include "collision_conversions.h"
#include "collision_params.h"
#include "feature_conversions.h"
#include "input_checks.h"
#include "jacobian_conversions.h"
#include "learning_switches.h"
#include "live_params.h"
#include "step_feed.h"

#include "visual_collision_learning/CollisionLearnerLiveConfig.h"
#include "visual_collision_learning/collision/step_assembler.h"
#include "visual_collision_learning/common/file_identity.h"

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <std_srvs/SetBool.h>

#include <memory>
#include <mutex>

namespace visual_collision_learning {
class CollisionLearnerNodelet : public nodelet::Nodelet {
 public:
  ~CollisionLearnerNodelet() override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!files_ || !learner_) return;
    if (learner_->config().learning) learner_->setLearning(false);  // unloaded mid-session: its geometry too
    files_->save(*learner_);
  }

 private:
  struct Frame {  // a FeatureFrame with its core conversion, made once
    FeatureFrameConstPtr msg;
    vision::FeatureSet features;
  };
  void onInit() override;
  void process();
  bool onSetLearning(std_srvs::SetBool::Request& request, std_srvs::SetBool::Response& response);
  std::string setLearning(bool on);

  // Subscriptions, service and publications
  ros::Subscriber features_sub_, body_sub_, cluster_sub_, grid_sub_;
  ros::ServiceServer set_learning_srv_;
  ros::Publisher state_pub_;
  // Processing state
  std::mutex mutex_;
  collision::CollisionLearnerConfig config_;
  std::unique_ptr<collision::CollisionLearner> learner_;
  std::unique_ptr<collision::StepAssembler<Frame>> assembler_;
  std::unique_ptr<StepFeed<collision::StepAssembler<Frame>>> steps_;
  std::string noise_store_path_;
  std::unique_ptr<CollisionLearnerFiles> files_;  // the memory and the contact geometry
  // A soak switches learning on hundreds of times; re-reading an unchanged 10 MB file each time only churned the heap.
  ChangedFileReader noise_store_reader_;
  std::unique_ptr<LearningSwitches> switches_;
  std::unique_ptr<LiveParams<CollisionLearnerLiveConfig>> live_;  // switch scale, recogniser thresholds
  std::uint32_t last_processed_ = 0;  // the command last stepped: where a learning switch falls
  std::unique_ptr<CollisionPictures> pictures_;
};

void CollisionLearnerNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  CollisionLearnerNodeParams params;
  std::string body_topic;
  try {
    ParamReader p = ParamReader::fromNodeHandle(pnh);
    params = readCollisionLearnerNodeParams(p);
    body_topic = readBodyTopic(p);
    p.ignore("live");  // LiveParams' own copies
    p.rejectUnknown();
    config_ = params.config;
    learner_ = std::make_unique<collision::CollisionLearner>(config_, std::make_shared<jacobian::JacobianGrid>(),
                                                             std::make_shared<vision::NoiseFeatureStore>());
  } catch (const std::exception& e) {
    NODELET_FATAL("invalid parameter %s", e.what());
    throw;
  }
  noise_store_path_ = params.noise_store_path;
  files_ = std::make_unique<CollisionLearnerFiles>(params, getName());
  files_->load(*learner_);
  assembler_ = std::make_unique<collision::StepAssembler<Frame>>(std::int64_t(params.stamp_tolerance * 1e9), 1e-6,
                                                                  params.max_probe_step);
  state_pub_ = nh.advertise<CollisionState>("collision_state", 50);
  pictures_ = std::make_unique<CollisionPictures>(nh, pnh, ros::Duration(params.stamp_tolerance));
  set_learning_srv_ = pnh.advertiseService("set_learning", &CollisionLearnerNodelet::onSetLearning, this);
  switches_ = std::make_unique<LearningSwitches>(pnh, params.replay_switches);
  live_ = std::make_unique<LiveParams<CollisionLearnerLiveConfig>>(pnh, [this, &pnh] {
    ParamReader p = ParamReader::fromNodeHandle(pnh);
    const collision::CollisionLearnerConfig config = readCollisionLearnerConfig(p);
    std::lock_guard<std::mutex> lock(mutex_);
    learner_->setLiveConfig(config);
  });
  features_sub_ = nh.subscribe<FeatureFrame>("features", 20, [this](const FeatureFrameConstPtr& m) {
    std::shared_ptr<Frame> frame;
    try {
      frame = std::make_shared<Frame>(Frame{m, fromMessage(*m)});
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(1.0, "%s: features refused: %s", getName().c_str(), e.what());
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    assembler_->addFrame(static_cast<std::int64_t>(m->header.stamp.toNSec()), frame);
    process();
  });
  steps_ = std::make_unique<StepFeed<collision::StepAssembler<Frame>>>(nh, getName(), mutex_, *assembler_,
                                                                       [this] { process(); }, jointCountProblem);
  body_sub_ = nh.subscribe<BodyObservation>(body_topic, 50, refusingBad<BodyObservation>(getName(), body_topic, [this](const BodyObservationConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    assembler_->addBody(toBodyReading(*m));
    process();
  }));
  // For the emerged-feature filter, the arm's appearance: the clusters' members lie wherever the arm moved most.
  if (body_topic != "body") cluster_sub_ = nh.subscribe<BodyObservation>("body", 50, refusingBad<BodyObservation>(getName(), "body", [this](const BodyObservationConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    assembler_->addClusterBody(toBodyReading(*m));
  }));
  grid_sub_ = nh.subscribe<JacobianGrid>("jacobian_grid", 1, refusingBad<JacobianGrid>(getName(), "jacobian_grid", [this](const JacobianGridConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    learner_->setJacobianGrid(std::make_shared<jacobian::JacobianGrid>(fromMessage(*m)));
  }));
  NODELET_INFO("collision learner ready: %zu recogniser(s), memory of %zu feature(s), learning %s",
               config_.recognizers.size(), learner_->memory().size(), config_.learning ? "on" : "off");
}

bool CollisionLearnerNodelet::onSetLearning(std_srvs::SetBool::Request& request, std_srvs::SetBool::Response& response) {
  std::lock_guard<std::mutex> lock(mutex_);
  response.message = setLearning(request.data);
  response.success = true;
  return true;
}

std::string CollisionLearnerNodelet::setLearning(bool on) {
  if (on && !noise_store_path_.empty()) {
    // The noise store is body acquisition's output: read it when learning starts (not at load), and again
    // only when the file has changed since.
    try {
      noise_store_reader_.readIfChanged(noise_store_path_, [this](const std::string& path) {
        learner_->setNoiseStore(std::make_shared<vision::NoiseFeatureStore>(vision::NoiseFeatureStore::load(path)));
      });
    } catch (const std::exception& e) {
      NODELET_WARN("%s: learning without the noise filter", e.what());
    }
  }
  const std::string geometry = learner_->setLearning(on);
  if (!geometry.empty()) NODELET_INFO("%s", geometry.c_str());
  if (!on) files_->save(*learner_);
  switches_->announce(on, last_processed_);
  const std::string said = std::string("learning ") + (on ? "on" : "off") + " after command " +
                           std::to_string(last_processed_) + ", " + std::to_string(learner_->memory().size()) +
                           " feature(s) memorised";
  NODELET_INFO("%s", said.c_str());
  return said;
}

void CollisionLearnerNodelet::process() {
  for (const auto& d : assembler_->takeDropped()) NODELET_DEBUG("step %u not paired: %s", d.step.id, d.reason.c_str());
  for (const auto& item : assembler_->takeReady()) {
    switches_->applyBefore(item.pair.step.id, [this](bool on) { setLearning(on); });
    last_processed_ = item.pair.step.id;
    collision::StepReport report;
    try {
      if (!item.probe) learner_->resetBodyPosition();  // repositioned: where the body is now is unknown
      const auto& seen = item.cluster ? item.cluster : item.body;
      if (seen && seen->found) learner_->addBodyFeatures(item.pair.after->features, seen->members);
      collision::StepInput input = toStepInput(item.pair.before->features, item.pair.after->features, item.pair.step, item.body);
      input.after_depth = pictures_->depthAt(item.pair.after->msg->header.stamp);
      report = learner_->step(input);
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(1.0, "command %u: %s", item.pair.step.id, e.what());
      continue;
    }
    const std_msgs::Header& header = item.pair.after->msg->header;
    state_pub_.publish(CollisionStateConstPtr(toCollisionState(report, header, item.pair.step.id)));
    pictures_->show(item.pair.after->features, report, header);
  }
}

}  // namespace visual_collision_learning

PLUGINLIB_EXPORT_CLASS(visual_collision_learning::CollisionLearnerNodelet, nodelet::Nodelet)

// The only reader of ground_truth/: judges every body observation and every frame pair's matches
// against the simulator's labels, depth and link poses, and writes results_dir/metrics.json when the
// experiment driver says it is done.
#include "param_reader.h"
#include "scene_params.h"

#include "visual_collision_learning/BodyObservation.h"
#include "visual_collision_learning/BodyVerdict.h"
#include "visual_collision_learning/ExperimentStatus.h"
#include "visual_collision_learning/FeatureFrame.h"
#include "visual_collision_learning/FeatureMatches.h"
#include "visual_collision_learning/GroundTruthState.h"
#include "visual_collision_learning/JacobianGrid.h"
#include "visual_collision_learning/JacobianPrediction.h"
#include "visual_collision_learning/StepResult.h"
#include "visual_collision_learning/evaluation/jacobian_evaluation.h"
#include "visual_collision_learning/sim/arm_kinematics.h"
#include "visual_collision_learning/sim/pinhole_camera.h"
#include "visual_collision_learning/evaluation/body_evaluation.h"
#include "visual_collision_learning/common/json.h"
#include "visual_collision_learning/common/atomic_file.h"

#include <cv_bridge/cv_bridge.h>
#include <nodelet/nodelet.h>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <chrono>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <sys/stat.h>

namespace visual_collision_learning {

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

double rate(int part, int whole) { return whole > 0 ? static_cast<double>(part) / whole : std::nan(""); }

/// Keeps the last `capacity` items by stamp.
template <typename T>
class StampBuffer {
 public:
  explicit StampBuffer(std::size_t capacity) : capacity_(capacity) {}
  void put(std::int64_t stamp, T value) {
    items_[stamp] = std::move(value);
    while (items_.size() > capacity_) items_.erase(items_.begin());
  }
  const T* get(std::int64_t stamp) const {
    auto it = items_.find(stamp);
    return it == items_.end() ? nullptr : &it->second;
  }

 private:
  std::size_t capacity_;
  std::map<std::int64_t, T> items_;
};

struct BodyTally {
  int poses = 0, found = 0, near = 0, on = 0;
};
struct MatchTally {
  int pairs = 0;
  evaluation::HandMatchCounts counts;
};

/// Sums the per-command results of the probes only: other commands (repositioning) are not scored.
BodyTally tally(const std::map<std::uint32_t, evaluation::BodyVerdict>& verdicts, const std::set<std::uint32_t>& probes) {
  BodyTally t;
  for (std::uint32_t id : probes) {
    auto it = verdicts.find(id);
    ++t.poses;  // a probe without an observation counts as not found
    if (it == verdicts.end()) continue;
    t.found += it->second.found;
    t.near += it->second.near_link;
    t.on += it->second.on_link;
  }
  return t;
}

MatchTally tally(const std::map<std::uint32_t, evaluation::HandMatchCounts>& counts, const std::set<std::uint32_t>& probes) {
  MatchTally t;
  for (std::uint32_t id : probes) {
    auto it = counts.find(id);
    if (it == counts.end()) continue;
    ++t.pairs;
    t.counts += it->second;
  }
  return t;
}

}  // namespace

class EvaluatorNodelet : public nodelet::Nodelet {
 private:
  void onInit() override;
  void onBody(const BodyObservationConstPtr& msg, bool primary);
  void onMatches(const FeatureMatchesConstPtr& msg);
  void onStatus(const ExperimentStatusConstPtr& msg);
  /// Judges what has its ground truth; what has not waits for it (messages arrive in any order).
  void drain();
  bool judgeBody(const BodyObservation& body);
  bool judgeMatches(const FeatureMatches& matches);
  void recordTrueJacobian(const BodyObservation& body, const cv::Mat& labels);
  Json jacobianBlock();
  void writeMetrics();

  // Subscriptions
  ros::Subscriber labels_sub_, depth_sub_, truth_sub_, info_sub_, features_sub_, body_sub_, compare_sub_,
      matches_sub_, status_sub_, step_sub_, grid_sub_, online_sub_, prediction_sub_;

  // Publications
  ros::Publisher written_pub_, verdict_pub_;
  ros::WallTimer write_timer_;

  // Processing state
  std::mutex mutex_;
  std::string results_dir_, primary_matcher_;
  double near_px_ = 15.0, match_tolerance_px_ = 3.0;
  StampBuffer<sensor_msgs::ImageConstPtr> labels_{32}, depth_{32};
  StampBuffer<GroundTruthStateConstPtr> truth_{32};
  StampBuffer<FeatureFrameConstPtr> features_{32};
  sensor_msgs::CameraInfoConstPtr info_;
  std::deque<BodyObservationConstPtr> pending_bodies_;
  std::deque<FeatureMatchesConstPtr> pending_matches_;
  std::map<std::string, std::map<std::uint32_t, evaluation::BodyVerdict>> verdicts_;  // by matcher, command id
  std::map<std::string, std::map<std::uint32_t, evaluation::HandMatchCounts>> hand_;
  std::map<std::string, std::set<std::uint32_t>> probes_;  // by phase
  // Jacobian ground truth: the exact Jacobian of the 3-D point under each observed body, at q before.
  struct TrueJacobianSample {
    Eigen::Vector2d q;   // before the command [rad]
    Eigen::Vector2d dq;  // the joint motion [rad]
    Eigen::Matrix2d J;   // exact Jacobian of the surface point under this command's body [px/rad]
  };
  std::map<std::uint32_t, TrueJacobianSample> true_jacobians_;
  std::map<std::uint32_t, StepResultConstPtr> steps_;
  std::map<std::uint32_t, JacobianPredictionConstPtr> predictions_;
  JacobianGridConstPtr grid_, online_grid_;
  std::unique_ptr<sim::ArmKinematics> kinematics_;
  sim::StereoRig rig_;
  std::vector<double> feature_ms_, body_ms_, bare_sift_ms_;
  std::map<std::string, ExperimentStatusConstPtr> phase_status_;
  ExperimentStatusConstPtr last_status_;
  std::uint64_t frames_ = 0;
  ros::WallTime start_;
  bool written_ = false;
};

void EvaluatorNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  try {
    ParamReader p = ParamReader::fromNodeHandle(pnh);
    p.get("results_dir", results_dir_);
    if (results_dir_.empty()) throw ParamError(p.fullName("results_dir") + ": required (where metrics.json goes)");
    p.get("near_link_px", near_px_);
    p.get("match_tolerance_px", match_tolerance_px_);
    p.get("primary_matcher", primary_matcher_);
    ParamReader scene_params = p.child("scene");  // ground truth: the evaluator may know the arm
    const sim::SceneConfig scene = readScene(scene_params);
    kinematics_ = std::make_unique<sim::ArmKinematics>(scene.arm);
    rig_ = sim::makeStereoRig(scene.camera);
    if (!(near_px_ > 0 && near_px_ < 200)) throw ParamError(p.fullName("near_link_px") + ": must be in (0, 200) px");
    if (!(match_tolerance_px_ > 0 && match_tolerance_px_ < 50)) throw ParamError(p.fullName("match_tolerance_px") + ": must be in (0, 50) px");
    p.rejectUnknown();
  } catch (const std::exception& e) {
    NODELET_FATAL("invalid parameter %s", e.what());
    throw;
  }
  ::mkdir(results_dir_.c_str(), 0755);
  start_ = ros::WallTime::now();
  written_pub_ = nh.advertise<std_msgs::String>("evaluation/written", 1, true);
  verdict_pub_ = nh.advertise<BodyVerdict>("evaluation/body", 50);
  auto keep = [this](StampBuffer<sensor_msgs::ImageConstPtr>& buffer) {
    return [this, &buffer](const sensor_msgs::ImageConstPtr& m) {
      std::lock_guard<std::mutex> lock(mutex_);
      buffer.put(static_cast<std::int64_t>(m->header.stamp.toNSec()), m);
      drain();
    };
  };
  labels_sub_ = nh.subscribe<sensor_msgs::Image>("ground_truth/labels", 10, keep(labels_));
  depth_sub_ = nh.subscribe<sensor_msgs::Image>("stereo/depth/image_raw", 10, keep(depth_));
  truth_sub_ = nh.subscribe<GroundTruthState>("ground_truth/state", 20, [this](const GroundTruthStateConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    truth_.put(static_cast<std::int64_t>(m->header.stamp.toNSec()), m);
    drain();
  });
  info_sub_ = nh.subscribe<sensor_msgs::CameraInfo>("stereo/left/camera_info", 2, [this](const sensor_msgs::CameraInfoConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    info_ = m;
  });
  features_sub_ = nh.subscribe<FeatureFrame>("features", 20, [this](const FeatureFrameConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    features_.put(static_cast<std::int64_t>(m->header.stamp.toNSec()), m);
    feature_ms_.push_back(m->processing_ms);
    bare_sift_ms_.push_back(m->sift_ms);
    ++frames_;
    drain();
  });
  body_sub_ = nh.subscribe<BodyObservation>("body", 50, [this](const BodyObservationConstPtr& m) { onBody(m, true); });
  compare_sub_ = nh.subscribe<BodyObservation>("body_detector/compare", 50,
                                                [this](const BodyObservationConstPtr& m) { onBody(m, false); });
  matches_sub_ = nh.subscribe("body_detector/matches", 50, &EvaluatorNodelet::onMatches, this);
  status_sub_ = nh.subscribe("experiment/status", 20, &EvaluatorNodelet::onStatus, this);
  step_sub_ = nh.subscribe<StepResult>("arm/step", 50, [this](const StepResultConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    steps_[m->id] = m;
  });
  grid_sub_ = nh.subscribe<JacobianGrid>("jacobian_grid", 2, [this](const JacobianGridConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    grid_ = m;
  });
  online_sub_ = nh.subscribe<JacobianGrid>("jacobian_estimator/online_grid", 2, [this](const JacobianGridConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    online_grid_ = m;
  });
  prediction_sub_ = nh.subscribe<JacobianPrediction>("jacobian_estimator/predictions", 50,
                                                     [this](const JacobianPredictionConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    predictions_[m->id] = m;
  });
  NODELET_INFO("evaluator ready: results in %s", results_dir_.c_str());
}

void EvaluatorNodelet::onBody(const BodyObservationConstPtr& msg, bool primary) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (primary) {
    if (primary_matcher_.empty()) primary_matcher_ = msg->matcher;
    body_ms_.push_back(msg->processing_ms);
  }
  pending_bodies_.push_back(msg);
  drain();
}

void EvaluatorNodelet::onMatches(const FeatureMatchesConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  pending_matches_.push_back(msg);
  drain();
}

void EvaluatorNodelet::drain() {
  for (std::size_t n = pending_bodies_.size(); n > 0; --n) {
    BodyObservationConstPtr b = pending_bodies_.front();
    pending_bodies_.pop_front();
    if (!judgeBody(*b)) pending_bodies_.push_back(b);
  }
  for (std::size_t n = pending_matches_.size(); n > 0; --n) {
    FeatureMatchesConstPtr m = pending_matches_.front();
    pending_matches_.pop_front();
    if (!judgeMatches(*m)) pending_matches_.push_back(m);
  }
  // Nothing waits forever: the buffers hold 32 frames, so older items can no longer be judged.
  while (pending_bodies_.size() > 64) pending_bodies_.pop_front();
  while (pending_matches_.size() > 64) pending_matches_.pop_front();
}

bool EvaluatorNodelet::judgeBody(const BodyObservation& body) {
  const sensor_msgs::ImageConstPtr* labels = labels_.get(static_cast<std::int64_t>(body.header.stamp.toNSec()));
  if (!labels) return false;
  cv_bridge::CvImageConstPtr cv = cv_bridge::toCvShare(*labels, sensor_msgs::image_encodings::MONO8);
  const evaluation::BodyVerdict v =
      evaluation::judgeBody(cv->image, body.found, cv::Point2d(body.position.x, body.position.y), near_px_);
  BodyVerdictPtr verdict = boost::make_shared<BodyVerdict>();
  verdict->header = body.header;
  verdict->id = body.id;
  verdict->matcher = body.matcher;
  verdict->found = v.found;
  verdict->near_link = v.near_link;
  verdict->on_link = v.on_link;
  verdict->distance_px = v.distance_px;
  verdict_pub_.publish(BodyVerdictConstPtr(verdict));
  verdicts_[body.matcher][body.id] = v;
  if (body.found && body.matcher == primary_matcher_) recordTrueJacobian(body, cv->image);
  return true;
}

bool EvaluatorNodelet::judgeMatches(const FeatureMatches& m) {
  const auto after_stamp = static_cast<std::int64_t>(m.header.stamp.toNSec());
  const auto before_stamp = static_cast<std::int64_t>(m.before_stamp.toNSec());
  const FeatureFrameConstPtr* fb = features_.get(before_stamp);
  const FeatureFrameConstPtr* fa = features_.get(after_stamp);
  const sensor_msgs::ImageConstPtr* lb = labels_.get(before_stamp);
  const sensor_msgs::ImageConstPtr* db = depth_.get(before_stamp);
  const GroundTruthStateConstPtr* tb = truth_.get(before_stamp);
  const GroundTruthStateConstPtr* ta = truth_.get(after_stamp);
  if (!fb || !fa || !lb || !db || !tb || !ta || !info_) return false;
  evaluation::HandMatchInput in;
  for (const Keypoint& k : (*fb)->keypoints) in.before_points.emplace_back(k.x, k.y);
  for (const Keypoint& k : (*fa)->keypoints) in.after_points.emplace_back(k.x, k.y);
  for (std::size_t i = 0; i < m.before_indices.size() && i < m.after_indices.size(); ++i) {
    in.matches.emplace_back(static_cast<int>(m.before_indices[i]), static_cast<int>(m.after_indices[i]));
  }
  in.before_labels = cv_bridge::toCvShare(*lb, sensor_msgs::image_encodings::MONO8)->image;
  in.before_depth = cv_bridge::toCvShare(*db, sensor_msgs::image_encodings::TYPE_32FC1)->image;
  in.link2_before = poseFromMsg((*tb)->link2_pose);
  in.link2_after = poseFromMsg((*ta)->link2_pose);
  in.link2_length = (poseFromMsg((*tb)->tool_pose).translation() - in.link2_before.translation()).norm();
  in.camera.fx = info_->K[0];
  in.camera.fy = info_->K[4];
  in.camera.cx = info_->K[2];
  in.camera.cy = info_->K[5];
  in.camera.width = static_cast<int>(info_->width);
  in.camera.height = static_cast<int>(info_->height);
  in.camera.world_from_optical = poseFromMsg((*tb)->left_camera_pose);
  in.tolerance_px = match_tolerance_px_;
  const evaluation::HandMatchCounts c = evaluation::evaluateHandMatching(in);
  hand_[m.matcher][m.id] = c;
  return true;
}

void EvaluatorNodelet::recordTrueJacobian(const BodyObservation& body, const cv::Mat& labels) {
  const auto step = steps_.find(body.id);
  const sensor_msgs::ImageConstPtr* depth = depth_.get(static_cast<std::int64_t>(body.header.stamp.toNSec()));
  if (step == steps_.end() || !depth || step->second->q_before.size() != 2 || step->second->q_after.size() != 2) return;
  const int u = static_cast<int>(std::lround(body.position.x)), r = static_cast<int>(std::lround(body.position.y));
  if (u < 0 || r < 0 || u >= labels.cols || r >= labels.rows) return;
  const int link = labels.at<std::uint8_t>(r, u);
  if (link != 1 && link != 2) return;  // the body position is off the arm: no surface point to follow
  const float z = cv_bridge::toCvShare(*depth, sensor_msgs::image_encodings::TYPE_32FC1)->image.at<float>(r, u);
  if (!std::isfinite(z)) return;
  const Eigen::Vector2d q_after(step->second->q_after[0], step->second->q_after[1]);
  const Eigen::Vector2d q_before(step->second->q_before[0], step->second->q_before[1]);
  const sim::ArmPoses after = kinematics_->poses(q_after);
  const Eigen::Vector3d world = rig_.left.backProject(body.position.x, body.position.y, z);
  const Eigen::Vector3d in_link = (link == 1 ? after.link1 : after.link2).inverse() * world;
  true_jacobians_[body.id] = {q_before, q_after - q_before,
                              evaluation::trueImageJacobian(*kinematics_, rig_.left, link, in_link, q_before)};
}

Json EvaluatorNodelet::jacobianBlock() {
  
  Json block = Json::object();
  const std::set<std::uint32_t>& learn = probes_["jacobian_learning"];
  const std::uint32_t n1 = grid_->n1, n2 = grid_->n2;
  const Eigen::Vector2d q_min(grid_->q_min[0], grid_->q_min[1]), q_max(grid_->q_max[0], grid_->q_max[1]);
  const Eigen::Vector2d step = (q_max - q_min).cwiseQuotient(Eigen::Vector2d(n1 - 1, n2 - 1));
  std::vector<double> errors;
  Json cell_errors = Json::array();
  int valid = 0;
  for (std::uint32_t i = 0; i < n1; ++i) {
    Json row = Json::array();
    for (std::uint32_t j = 0; j < n2; ++j) {
      const std::size_t k = i * n2 + j;
      const Eigen::Vector2d node = q_min + Eigen::Vector2d(i * step[0], j * step[1]);
      // Each test's body may be another part of the arm (the paper's Sec. 4.5): the reference is the
      // least-squares fit to the exact motions J_true,s dq_s of each test's own body point, i.e. what the
      // estimator would find from perfect observations of the same points.
      Eigen::Matrix2d qqt = Eigen::Matrix2d::Zero(), xqt = Eigen::Matrix2d::Zero();
      int n = 0;
      for (std::uint32_t id : learn) {
        auto t = true_jacobians_.find(id);
        if (t == true_jacobians_.end() || (t->second.q - node).cwiseAbs().maxCoeff() > 1e-3) continue;
        const Eigen::Vector2d& dq = t->second.dq;
        qqt += dq * dq.transpose();
        xqt += (t->second.J * dq) * dq.transpose();
        ++n;
      }
      const bool have_truth = n >= 2 && std::abs(qqt.determinant()) > 1e-12;
      const Eigen::Matrix2d truth = have_truth ? Eigen::Matrix2d(xqt * qqt.inverse()) : Eigen::Matrix2d::Zero();
      double e = std::nan("");
      if (grid_->valid[k]) {
        ++valid;
        if (have_truth) {
          Eigen::Matrix2d est;
          est << grid_->J[4 * k], grid_->J[4 * k + 1], grid_->J[4 * k + 2], grid_->J[4 * k + 3];
          e = evaluation::relativeError(est, truth);
          errors.push_back(e);
        }
      }
      row.push_back(e);
    }
    cell_errors.push_back(row);
  }
  std::sort(errors.begin(), errors.end());
  auto pct = [&](double p) { return errors.empty() ? std::nan("") : errors[std::min(errors.size() - 1, static_cast<std::size_t>(p * errors.size()))]; };
  block["cells"] = static_cast<int>(n1 * n2);
  block["valid_cells"] = valid;
  block["cells_with_truth"] = static_cast<int>(errors.size());
  block["median_rel_error"] = errors.empty() ? std::nan("") : errors[errors.size() / 2];
  block["p90_rel_error"] = pct(0.9);
  // Held-out commands: the prediction J(q) dq against the displacement the body detector saw.
  std::vector<double> batch, online;
  for (std::uint32_t id : probes_["jacobian_prediction"]) {
    auto p = predictions_.find(id);
    if (p == predictions_.end()) continue;
    const Eigen::Vector2d obs(p->second->dx_observed[0], p->second->dx_observed[1]);
    const Eigen::Vector2d b(p->second->dx_batch[0], p->second->dx_batch[1]);
    const Eigen::Vector2d o(p->second->dx_online[0], p->second->dx_online[1]);
    if (obs.norm() < 1e-9) continue;
    if (b.allFinite()) batch.push_back((b - obs).norm() / obs.norm());
    if (o.allFinite()) online.push_back((o - obs).norm() / obs.norm());
  }
  block["held_out"] = static_cast<int>(batch.size());
  block["prediction_median_rel_error"] = median(batch);
  block["online_prediction_median_rel_error"] = median(online);
  block["online_predictions"] = static_cast<int>(online.size());
  block["cell_rel_error"] = cell_errors;
  return block;
}

void EvaluatorNodelet::onStatus(const ExperimentStatusConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  last_status_ = msg;
  if (msg->phase_done) phase_status_[msg->phase] = msg;
  if (msg->probe_id != 0) {
    std::set<std::uint32_t>& probes = probes_[msg->phase];
    probes.insert(msg->probe_id);
    if (msg->phase == "body_acquisition" && probes.size() % 10 == 0) {
      const BodyTally t = tally(verdicts_[primary_matcher_], probes);
      const MatchTally h = tally(hand_[primary_matcher_], probes);
      NODELET_INFO("[evaluator] %s %u/%u: body found %.1f%%, around link %.1f%%, on link %.1f%%; hand matches right %.1f%%",
                   msg->phase.c_str(), msg->index, msg->total, 100.0 * rate(t.found, t.poses),
                   100.0 * rate(t.near, t.poses), 100.0 * rate(t.on, t.poses),
                   100.0 * rate(h.counts.success, h.counts.features));
    }
  }
  if (msg->experiment_done && !written_) {
    written_ = true;
    // Let the last observations of the run arrive and be judged before writing.
    write_timer_ = getNodeHandle().createWallTimer(ros::WallDuration(1.5), [this](const ros::WallTimerEvent&) {
      std::lock_guard<std::mutex> lock(mutex_);
      writeMetrics();
    }, true);
  }
}

void EvaluatorNodelet::writeMetrics() {
  
  Json root = Json::object();
  root["seed"] = last_status_ ? static_cast<int>(last_status_->seed) : 0;
  root["aborted"] = last_status_ && last_status_->phase == "aborted";
  Json phases = Json::array();
  if (last_status_) {
    for (const auto& p : last_status_->phases) phases.push_back(p);
  }
  root["phases"] = phases;
  auto bodyBlock = [](const BodyTally& t) {
    Json b = Json::object();
    b["poses"] = t.poses;
    b["found_rate"] = rate(t.found, t.poses);
    b["around_link_rate"] = rate(t.near, t.poses);
    b["on_link_rate"] = rate(t.on, t.poses);
    return b;
  };
  auto matchBlock = [](const MatchTally& t) {
    Json b = Json::object();
    b["pairs"] = t.pairs;
    b["avg_features"] = t.pairs > 0 ? static_cast<double>(t.counts.features) / t.pairs : std::nan("");
    b["success_rate"] = rate(t.counts.success, t.counts.features);
    b["no_match_rate"] = rate(t.counts.no_match, t.counts.features);
    b["wrong_match_rate"] = rate(t.counts.wrong, t.counts.features);
    // SIFT itself re-detects only part of the hand after a motion; no matcher can do better than this.
    b["repeatable_rate"] = rate(t.counts.repeatable, t.counts.features);
    b["success_of_repeatable_rate"] = rate(t.counts.success, t.counts.repeatable);
    return b;
  };
  const std::set<std::uint32_t>& body_probes = probes_["body_acquisition"];
  if (!body_probes.empty() && !verdicts_.empty()) {
    Json block = bodyBlock(tally(verdicts_[primary_matcher_], body_probes));
    block["matcher"] = primary_matcher_;
    Json by = Json::object();
    for (const auto& kv : verdicts_) by[kv.first] = bodyBlock(tally(kv.second, body_probes));
    block["by_matcher"] = by;
    root["body_extraction"] = block;
  }
  if (!body_probes.empty() && !hand_.empty()) {
    Json block = matchBlock(tally(hand_[primary_matcher_], body_probes));
    block["matcher"] = primary_matcher_;
    block["tolerance_px"] = match_tolerance_px_;
    Json by = Json::object();
    for (const auto& kv : hand_) by[kv.first] = matchBlock(tally(kv.second, body_probes));
    block["by_matcher"] = by;
    root["sift_matching"] = block;
  }
  if (grid_ && !probes_["jacobian_learning"].empty()) root["jacobian"] = jacobianBlock();
  Json timing = Json::object();
  timing["wall_s"] = (ros::WallTime::now() - start_).toSec();
  timing["frames"] = static_cast<double>(frames_);
  const double fe = median(feature_ms_), bd = median(body_ms_), sift = median(bare_sift_ms_);
  timing["feature_extraction_ms"] = fe;
  timing["body_detection_ms"] = bd;
  timing["pipeline_ms"] = fe + bd;
  timing["bare_sift_ms"] = sift;
  timing["pipeline_to_sift_ratio"] = (fe + bd) / sift;
  Json per_phase = Json::object();
  for (const auto& kv : phase_status_) {
    Json p = Json::object();
    p["wall_s"] = kv.second->phase_wall_s;
    p["commands"] = static_cast<int>(kv.second->commands);
    per_phase[kv.first] = p;
  }
  timing["phases"] = per_phase;
  root["timing"] = timing;
  const std::string path = results_dir_ + "/metrics.json";
  try {
    writeFileAtomically(path, root.dump());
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

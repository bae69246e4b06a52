// Image-Jacobian grid (paper Sec. 3.2): every body observation of a small command started on a grid node
// is a sample (dq from the joint readings, dx from the body's motion); each node's J is the least-squares
// fit of its samples. Optionally the grid keeps learning from every later command (Broyden). Reads only
// `arm/step` and the body (`body/tracked` by default, `body_source`): it works on a real arm the same way.
#include "body_tracking_conversions.h"
#include "input_checks.h"
#include "jacobian_conversions.h"
#include "param_reader.h"

#include "visual_collision_learning/BodyObservation.h"
#include "visual_collision_learning/JacobianGrid.h"
#include "visual_collision_learning/JacobianPrediction.h"
#include "visual_collision_learning/StepResult.h"
#include "visual_collision_learning/common/message_join.h"
#include "visual_collision_learning/jacobian/jacobian_estimator.h"

#include <nodelet/nodelet.h>
#include <sensor_msgs/CameraInfo.h>
#include <visualization_msgs/MarkerArray.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

#include <cmath>
#include <memory>
#include <mutex>

namespace visual_collision_learning {

class JacobianEstimatorNodelet : public nodelet::Nodelet {
 public:
  ~JacobianEstimatorNodelet() override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (estimator_ && estimator_->dirty()) save();
  }

 private:
  /// A command's step and its body, joined by command id.
  using StepBodyJoin = KeyedJoin<std::uint32_t, StepResultConstPtr, BodyObservationConstPtr>;

  void onInit() override;
  void learn(const StepResult& step, const BodyObservation& body);
  void publishGrid(const ros::Publisher& pub, const jacobian::JacobianGrid& grid, const char* source);
  void save();

  ros::Subscriber step_sub_, body_sub_, info_sub_;
  ros::Publisher grid_pub_, online_pub_, prediction_pub_, markers_pub_;
  ros::WallTimer save_timer_;

  // Processing state
  std::mutex mutex_;
  std::unique_ptr<jacobian::JacobianEstimator> estimator_;
  StepBodyJoin join_{64, JoinRetention::kRelease, [this](const std::uint32_t&, const StepBodyJoin::Record& r) {
                       learn(*r.get<0>(), *r.get<1>());
                     }};
  sensor_msgs::CameraInfoConstPtr info_;
};

void JacobianEstimatorNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  jacobian::JacobianEstimatorConfig config;
  jacobian::JacobianGridSpec& spec = config.grid;
  std::string load_path, body_topic;
  try {
    ParamReader p = ParamReader::fromNodeHandle(pnh);
    ParamReader g = p.child("grid");
    g.get("n1", spec.n1);
    g.get("n2", spec.n2);
    g.rejectUnknown();
    // The grid spans the arm's joint limits: the arm section of the scene file (or of a real arm's file),
    // loaded into ~scene. Nothing else of the scene is read here: it is no business of a learner.
    ParamReader arm = p.child("scene").child("arm");
    std::array<double, 2> q_min{{std::nan(""), std::nan("")}}, q_max = q_min;
    if (!arm.has("q_min") || !arm.has("q_max")) {
      throw ParamError(arm.fullName("q_min") + " and q_max: required, the arm's joint limits [rad]");
    }
    arm.get("q_min", q_min);
    arm.get("q_max", q_max);
    spec.q_min = Eigen::Vector2d(q_min[0], q_min[1]);
    spec.q_max = Eigen::Vector2d(q_max[0], q_max[1]);
    spec.validate();
    double& tolerance = config.assign_tolerance_rad;
    p.get("assign_tolerance", tolerance);
    if (!(tolerance > 0 && tolerance < 0.5)) throw ParamError(p.fullName("assign_tolerance") + ": must be in (0, 0.5) rad");
    p.get("min_samples", config.min_samples);
    if (config.min_samples < 2 || config.min_samples > 1000) throw ParamError(p.fullName("min_samples") + ": must be in [2, 1000]");
    p.get("max_condition", config.cell.max_condition);
    p.get("max_joint_step", config.max_joint_step_rad);
    body_topic = readBodyTopic(p);
    config.cell.validate();
    ParamReader online = p.child("online");
    online.get("enabled", config.online_enabled);
    online.get("alpha", config.online.alpha);
    std::string mode = "nearest";
    online.get("mode", mode);
    if (mode != "nearest" && mode != "bilinear") throw ParamError(online.fullName("mode") + ": must be nearest or bilinear");
    config.online.mode = mode == "nearest" ? jacobian::OnlineUpdateMode::kNearest : jacobian::OnlineUpdateMode::kBilinear;
    online.rejectUnknown();
    config.online.validate();
    p.get("model_path", config.model_path);
    p.get("load_model", load_path);
    p.rejectUnknown();
    estimator_ = std::make_unique<jacobian::JacobianEstimator>(config);
  } catch (const std::exception& e) {
    NODELET_FATAL("invalid parameter %s", e.what());
    throw;
  }
  try {  // a refused file is kept as it is (it may be repaired by hand), never overwritten (JacobianEstimator::load)
    if (!load_path.empty()) estimator_->load(load_path);
    const jacobian::JacobianGrid& grid = estimator_->grid();
    if (!load_path.empty()) NODELET_INFO("loaded %s: %d of %d cells valid", load_path.c_str(), grid.validCellCount(), grid.spec().cellCount());
  } catch (const std::exception& e) {
    NODELET_ERROR("%s; learning the grid from scratch", e.what());
  }

  grid_pub_ = nh.advertise<JacobianGrid>("jacobian_grid", 1, true);
  online_pub_ = pnh.advertise<JacobianGrid>("online_grid", 1, true);
  prediction_pub_ = pnh.advertise<JacobianPrediction>("predictions", 50);
  markers_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  // Intrinsics only to draw the arrows in rviz: camera calibration, not ground truth.
  info_sub_ = nh.subscribe<sensor_msgs::CameraInfo>("stereo/left/camera_info", 1, refusingBad<sensor_msgs::CameraInfo>(
      getName(), "stereo/left/camera_info", [this](const sensor_msgs::CameraInfoConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex_);
        info_ = m;
      }));
  step_sub_ = nh.subscribe<StepResult>("arm/step", 50, refusingBad<StepResult>(getName(), "arm/step", [this](const StepResultConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    join_.put<0>(m->id, m);
  }));
  body_sub_ = nh.subscribe<BodyObservation>(body_topic, 50, refusingBad<BodyObservation>(getName(), body_topic, [this](const BodyObservationConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    join_.put<1>(m->id, m);
  }));
  // Saving after every sample would rewrite the file a thousand times per sweep: once a second is plenty.
  save_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (estimator_->dirty()) save();
  });
  publishGrid(grid_pub_, estimator_->grid(), "batch");
  NODELET_INFO("jacobian estimator ready: %d x %d grid over q1 [%.3f, %.3f], q2 [%.3f, %.3f] rad, online %s",
               spec.n1, spec.n2, spec.q_min[0], spec.q_max[0], spec.q_min[1], spec.q_max[1], config.online_enabled ? "on" : "off");
}

void JacobianEstimatorNodelet::learn(const StepResult& step, const BodyObservation& body) {
  if (!body.found || !step.accepted || step.q_before.size() != 2 || step.q_after.size() != 2) return;
  const jacobian::JacobianLearnResult r = estimator_->learn(
      Eigen::Vector2d(step.q_before[0], step.q_before[1]), Eigen::Vector2d(step.q_after[0], step.q_after[1]),
      Eigen::Vector2d(body.displacement.x, body.displacement.y), Eigen::Vector2d(body.position.x, body.position.y));
  if (!r.sample) return;  // blocked: not a sample of the free-motion model (Eq. 5)

  if (r.cell_estimated) {
    // Often transient: a neighbour's return move (one grid step) is a sample of this node too, so a node
    // may hold three samples along one joint before its own tests arrive.
    const jacobian::CellJacobianResult& e = r.estimate;
    if (!e.valid) NODELET_DEBUG("cell (%d, %d) invalid for now: %s", r.node[0], r.node[1], e.reason.c_str());
    if (r.valid_cells_report) {
      const int cells = estimator_->grid().spec().cellCount();
      NODELET_INFO("[jacobian_estimator] %d of %d cells valid", *r.valid_cells_report, cells);
    }
    publishGrid(grid_pub_, estimator_->grid(), "batch");
    if (info_) {
      visualization_msgs::MarkerArrayPtr markers = boost::make_shared<visualization_msgs::MarkerArray>();
      toMessage(estimator_->arrows(), *info_, ros::Time::now(), *markers);
      markers_pub_.publish(visualization_msgs::MarkerArrayConstPtr(markers));
    }
  } else if (r.online_updated) {
    publishGrid(online_pub_, estimator_->online()->grid(), "online");
  }
  JacobianPredictionPtr prediction = boost::make_shared<JacobianPrediction>();
  prediction->header = body.header;
  prediction->id = step.id;
  toMessage(r.prediction, *prediction);
  prediction_pub_.publish(JacobianPredictionConstPtr(prediction));
}

void JacobianEstimatorNodelet::publishGrid(const ros::Publisher& pub, const jacobian::JacobianGrid& grid,
                                           const char* source) {
  JacobianGridPtr msg = boost::make_shared<JacobianGrid>();
  toMessage(grid, *msg);
  msg->header.stamp = ros::Time::now();
  msg->source = source;
  pub.publish(JacobianGridConstPtr(msg));
}

void JacobianEstimatorNodelet::save() {
  try {
    estimator_->save();
  } catch (const std::exception& e) {
    NODELET_ERROR("cannot save the Jacobian grid: %s", e.what());
  }
}

}  // namespace visual_collision_learning

PLUGINLIB_EXPORT_CLASS(visual_collision_learning::JacobianEstimatorNodelet, nodelet::Nodelet)

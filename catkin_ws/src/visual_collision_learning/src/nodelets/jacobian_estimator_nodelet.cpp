// Image-Jacobian grid (paper Sec. 3.2): every body observation of a small command started on a grid node
// is a sample (dq from the joint readings, dx from the body's motion); each node's J is the least-squares
// fit of its samples. Optionally the grid keeps learning from every later command (Broyden). Reads only
// `arm/step` and `body`: it works on a real arm the same way.
#include "jacobian_conversions.h"
#include "param_reader.h"

#include "visual_collision_learning/BodyObservation.h"
#include "visual_collision_learning/JacobianGrid.h"
#include "visual_collision_learning/JacobianPrediction.h"
#include "visual_collision_learning/StepResult.h"
#include "visual_collision_learning/jacobian/cell_jacobian.h"
#include "visual_collision_learning/jacobian/jacobian_grid.h"
#include "visual_collision_learning/jacobian/jacobian_grid_io.h"
#include "visual_collision_learning/jacobian/online_jacobian_grid.h"

#include <nodelet/nodelet.h>
#include <sensor_msgs/CameraInfo.h>
#include <visualization_msgs/MarkerArray.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>

namespace visual_collision_learning {

class JacobianEstimatorNodelet : public nodelet::Nodelet {
 public:
  ~JacobianEstimatorNodelet() override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (dirty_) save();
  }

 private:
  void onInit() override;
  void onStep(const StepResultConstPtr& msg);
  void onBody(const BodyObservationConstPtr& msg);
  void learn(const StepResult& step, const BodyObservation& body);
  void publish();
  void publishMarkers();
  void save();

  // Subscriptions
  ros::Subscriber step_sub_, body_sub_, info_sub_;

  // Publications
  ros::Publisher grid_pub_, online_pub_, prediction_pub_, markers_pub_;
  ros::WallTimer save_timer_;

  // Processing state
  std::mutex mutex_;
  jacobian::JacobianGrid grid_;
  jacobian::CellJacobianParams cell_params_;
  std::vector<std::vector<Eigen::Vector2d>> dq_, dx_;  // samples per node
  std::unique_ptr<jacobian::OnlineJacobianGrid> online_;
  jacobian::OnlineJacobianParams online_params_;
  bool online_enabled_ = false;
  double assign_tolerance_ = 1e-3;
  int min_samples_ = 4;
  std::string model_path_;
  bool dirty_ = false;
  int last_reported_valid_ = -1;
  std::map<std::uint32_t, StepResultConstPtr> steps_;
  std::map<std::uint32_t, BodyObservationConstPtr> bodies_;
  std::vector<Eigen::Vector2d> node_pixel_;  // where the body was first seen at each node [px], NaN if never
  sensor_msgs::CameraInfoConstPtr info_;
};

void JacobianEstimatorNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  jacobian::JacobianGridSpec spec;
  std::string load_path;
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
    p.get("assign_tolerance", assign_tolerance_);
    if (!(assign_tolerance_ > 0 && assign_tolerance_ < 0.5)) throw ParamError(p.fullName("assign_tolerance") + ": must be in (0, 0.5) rad");
    p.get("min_samples", min_samples_);
    if (min_samples_ < 2 || min_samples_ > 1000) throw ParamError(p.fullName("min_samples") + ": must be in [2, 1000]");
    p.get("max_condition", cell_params_.max_condition);
    cell_params_.validate();
    ParamReader online = p.child("online");
    online.get("enabled", online_enabled_);
    online.get("alpha", online_params_.alpha);
    std::string mode = "nearest";
    online.get("mode", mode);
    if (mode != "nearest" && mode != "bilinear") throw ParamError(online.fullName("mode") + ": must be nearest or bilinear");
    online_params_.mode = mode == "nearest" ? jacobian::OnlineUpdateMode::kNearest : jacobian::OnlineUpdateMode::kBilinear;
    online.rejectUnknown();
    online_params_.validate();
    p.get("model_path", model_path_);
    p.get("load_model", load_path);
    p.rejectUnknown();
  } catch (const std::exception& e) {
    NODELET_FATAL("invalid parameter %s", e.what());
    throw;
  }
  grid_ = jacobian::JacobianGrid(spec);
  node_pixel_.assign(spec.cellCount(), Eigen::Vector2d::Constant(std::nan("")));
  dq_.assign(spec.cellCount(), {});
  dx_.assign(spec.cellCount(), {});
  if (!load_path.empty()) {
    try {
      grid_ = jacobian::loadJacobianGrid(load_path);
      dq_.assign(grid_.spec().cellCount(), {});
      dx_.assign(grid_.spec().cellCount(), {});
      node_pixel_.assign(grid_.spec().cellCount(), Eigen::Vector2d::Constant(std::nan("")));
      NODELET_INFO("loaded %s: %d of %d cells valid", load_path.c_str(), grid_.validCellCount(), grid_.spec().cellCount());
    } catch (const std::exception& e) {
      // Keep the file as it is (it may be repaired by hand) and learn from scratch.
      NODELET_ERROR("%s; learning the grid from scratch", e.what());
      if (model_path_ == load_path) model_path_.clear();
    }
  }
  if (online_enabled_ && grid_.validCellCount() > 0) online_ = std::make_unique<jacobian::OnlineJacobianGrid>(grid_, online_params_);

  grid_pub_ = nh.advertise<JacobianGrid>("jacobian_grid", 1, true);
  online_pub_ = pnh.advertise<JacobianGrid>("online_grid", 1, true);
  prediction_pub_ = pnh.advertise<JacobianPrediction>("predictions", 50);
  markers_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  // Intrinsics only to draw the arrows in rviz: camera calibration, not ground truth.
  info_sub_ = nh.subscribe<sensor_msgs::CameraInfo>("stereo/left/camera_info", 1, [this](const sensor_msgs::CameraInfoConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    info_ = m;
  });
  step_sub_ = nh.subscribe("arm/step", 50, &JacobianEstimatorNodelet::onStep, this);
  body_sub_ = nh.subscribe("body", 50, &JacobianEstimatorNodelet::onBody, this);
  // Saving after every sample would rewrite the file a thousand times per sweep: once a second is plenty.
  save_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (dirty_) save();
  });
  publish();
  NODELET_INFO("jacobian estimator ready: %d x %d grid over q1 [%.3f, %.3f], q2 [%.3f, %.3f] rad, online %s",
               spec.n1, spec.n2, spec.q_min[0], spec.q_max[0], spec.q_min[1], spec.q_max[1], online_enabled_ ? "on" : "off");
}

void JacobianEstimatorNodelet::onStep(const StepResultConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto body = bodies_.find(msg->id);
  if (body != bodies_.end()) {
    learn(*msg, *body->second);
    bodies_.erase(body);
    return;
  }
  steps_[msg->id] = msg;
  while (steps_.size() > 64) steps_.erase(steps_.begin());
}

void JacobianEstimatorNodelet::onBody(const BodyObservationConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto step = steps_.find(msg->id);
  if (step != steps_.end()) {
    learn(*step->second, *msg);
    steps_.erase(step);
    return;
  }
  bodies_[msg->id] = msg;
  while (bodies_.size() > 64) bodies_.erase(bodies_.begin());
}

void JacobianEstimatorNodelet::learn(const StepResult& step, const BodyObservation& body) {
  if (!body.found || !step.accepted || step.q_before.size() != 2 || step.q_after.size() != 2) return;
  const Eigen::Vector2d q(step.q_before[0], step.q_before[1]);
  const Eigen::Vector2d dq = Eigen::Vector2d(step.q_after[0], step.q_after[1]) - q;
  const Eigen::Vector2d dx(body.displacement.x, body.displacement.y);
  if (dq.norm() < 1e-9) return;  // blocked: not a sample of the free-motion model (Eq. 5)

  JacobianPredictionPtr prediction = boost::make_shared<JacobianPrediction>();
  prediction->header = body.header;
  prediction->id = step.id;
  prediction->q = {q[0], q[1]};
  prediction->dq = {dq[0], dq[1]};
  prediction->dx_observed = {dx[0], dx[1]};
  const jacobian::JacobianLookup batch = grid_.lookup(q);
  const Eigen::Vector2d batch_dx = batch.valid ? Eigen::Vector2d(batch.J * dq) : Eigen::Vector2d::Constant(std::nan(""));
  prediction->dx_batch = {batch_dx[0], batch_dx[1]};
  prediction->dx_online = {std::nan(""), std::nan("")};
  if (online_) {
    const jacobian::JacobianLookup o = online_->lookup(q);
    if (o.valid) prediction->dx_online = {(o.J * dq)[0], (o.J * dq)[1]};
  }

  const Eigen::Vector2i node = grid_.nearestNode(q);
  const jacobian::JacobianGridSpec& spec = grid_.spec();
  prediction->assigned = (q - spec.nodePosture(node[0], node[1])).cwiseAbs().maxCoeff() <= assign_tolerance_;
  if (prediction->assigned) {
    const int k = spec.index(node[0], node[1]);
    if (!node_pixel_[k].allFinite()) node_pixel_[k] = Eigen::Vector2d(body.position.x, body.position.y);
    dq_[k].push_back(dq);
    dx_[k].push_back(dx);
    if (static_cast<int>(dq_[k].size()) >= min_samples_) {
      const jacobian::CellJacobianResult r = jacobian::estimateCellJacobian(dq_[k], dx_[k], cell_params_);
      grid_.setCell(node[0], node[1], jacobian::JacobianCell::fromEstimate(r));
      // Often transient: a neighbour's return move (one grid step) is a sample of this node too, so a node
      // may hold three samples along one joint before its own tests arrive.
      if (!r.valid) NODELET_DEBUG("cell (%d, %d) invalid for now: %s", node[0], node[1], r.reason.c_str());
      const int valid = grid_.validCellCount();
      if (valid != last_reported_valid_ && (valid % spec.n2 == 0 || valid == spec.cellCount())) {
        NODELET_INFO("[jacobian_estimator] %d of %d cells valid", valid, spec.cellCount());
        last_reported_valid_ = valid;
      }
      if (online_enabled_ && grid_.validCellCount() == spec.cellCount()) {
        online_ = std::make_unique<jacobian::OnlineJacobianGrid>(grid_, online_params_);  // restarts from the batch
      }
      dirty_ = true;
      publish();
      publishMarkers();
    }
  } else if (online_) {
    online_->update(q, dq, dx);  // after the prediction above, so that it was made without this sample
    JacobianGridPtr msg = boost::make_shared<JacobianGrid>();
    toMessage(online_->grid(), *msg);
    msg->header.stamp = ros::Time::now();
    msg->source = "online";
    online_pub_.publish(JacobianGridConstPtr(msg));
  }
  prediction_pub_.publish(JacobianPredictionConstPtr(prediction));
}

void JacobianEstimatorNodelet::publish() {
  JacobianGridPtr msg = boost::make_shared<JacobianGrid>();
  toMessage(grid_, *msg);
  msg->header.stamp = ros::Time::now();
  msg->source = "batch";
  grid_pub_.publish(JacobianGridConstPtr(msg));
}

void JacobianEstimatorNodelet::publishMarkers() {
  if (!info_) return;
  // The image plane drawn at 1 m in front of the left camera: pixel (u, v) sits at ((u - cx) / fx,
  // (v - cy) / fy, 1). Arrows show where each cell predicts the body goes for +5 deg on q1 (red) and
  // +10 deg on q2 (green), from where the body was seen at that node.
  const double fx = info_->K[0], fy = info_->K[4], cx = info_->K[2], cy = info_->K[5];
  visualization_msgs::MarkerArrayPtr array = boost::make_shared<visualization_msgs::MarkerArray>();
  const jacobian::JacobianGridSpec& spec = grid_.spec();
  for (int k = 0; k < spec.cellCount(); ++k) {
    const jacobian::JacobianCell& c = grid_.cells()[k];
    if (!c.valid || !node_pixel_[k].allFinite()) continue;
    for (int axis = 0; axis < 2; ++axis) {
      Eigen::Vector2d dq = Eigen::Vector2d::Zero();
      dq[axis] = axis == 0 ? 0.0873 : 0.1745;
      const Eigen::Vector2d from = node_pixel_[k], to = from + c.J * dq;
      visualization_msgs::Marker m;
      m.header.frame_id = info_->header.frame_id;
      m.header.stamp = ros::Time::now();
      m.ns = axis == 0 ? "jacobian_q1" : "jacobian_q2";
      m.id = k;
      m.type = visualization_msgs::Marker::ARROW;
      m.action = visualization_msgs::Marker::ADD;
      m.pose.orientation.w = 1.0;
      geometry_msgs::Point a, b;
      a.x = (from.x() - cx) / fx;
      a.y = (from.y() - cy) / fy;
      a.z = 1.0;
      b.x = (to.x() - cx) / fx;
      b.y = (to.y() - cy) / fy;
      b.z = 1.0;
      m.points = {a, b};
      m.scale.x = 0.003;
      m.scale.y = 0.006;
      m.scale.z = 0.006;
      m.color.r = axis == 0 ? 1.0f : 0.1f;
      m.color.g = axis == 0 ? 0.2f : 0.9f;
      m.color.b = 0.1f;
      m.color.a = 1.0f;
      array->markers.push_back(m);
    }
  }
  markers_pub_.publish(visualization_msgs::MarkerArrayConstPtr(array));
}

void JacobianEstimatorNodelet::save() {
  dirty_ = false;
  if (model_path_.empty()) return;
  try {
    const std::filesystem::path parent = std::filesystem::path(model_path_).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    jacobian::saveJacobianGrid(grid_, model_path_);
  } catch (const std::exception& e) {
    NODELET_ERROR("cannot save the Jacobian grid: %s", e.what());
  }
}

}  // namespace visual_collision_learning

PLUGINLIB_EXPORT_CLASS(visual_collision_learning::JacobianEstimatorNodelet, nodelet::Nodelet)

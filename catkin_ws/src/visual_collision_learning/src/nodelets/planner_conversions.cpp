#include "planner_conversions.h"

#include "input_checks.h"
#include "jacobian_conversions.h"

#include "visual_collision_learning/MotorCommand.h"
#include "visual_collision_learning/planning/planner_model.h"

#include <cv_bridge/cv_bridge.h>
#include <sensor_msgs/image_encodings.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace visual_collision_learning {

namespace {

geometry_msgs::Point point(const Eigen::Vector2d& px) {
  geometry_msgs::Point p;
  p.x = px.x();
  p.y = px.y();
  return p;
}

}  // namespace

std::unique_ptr<LiveParams<GridPlannerLiveConfig>> livePlannerParams(const ros::NodeHandle& private_nh,
                                                                     std::function<void(const PlannerParams&)> apply) {
  return std::make_unique<LiveParams<GridPlannerLiveConfig>>(private_nh, [private_nh, apply] {
    ParamReader p = ParamReader::fromNodeHandle(private_nh);
    apply(readPlannerParams(p));
  });
}

PlannerParams readPlannerParams(ParamReader& p) {
  PlannerParams out;
  ParamReader grid = p.child("grid");
  grid.get("m1", out.m1);
  grid.get("m2", out.m2);
  grid.get("margin_px", out.margin_px);
  grid.get("min_positions", out.min_positions);
  std::vector<double> extent;
  grid.get("extent", extent);
  grid.get("learn_phase", out.learn_phase);
  grid.rejectUnknown();
  planning::ImageGrid g;
  g.m1 = out.m1;
  g.m2 = out.m2;
  if (!extent.empty()) {
    if (extent.size() != 4) throw ParamError(grid.fullName("extent") + ": need [x_min, x_max, y_min, y_max] px, or [] for the body positions seen");
    g.x_min = extent[0];
    g.x_max = extent[1];
    g.y_min = extent[2];
    g.y_max = extent[3];
    out.fixed_grid = g;
  }
  g.validate();
  if (!(out.margin_px >= 0 && out.margin_px < 1000)) throw ParamError(grid.fullName("margin_px") + ": must be in [0, 1000) px");
  if (out.min_positions < 2) throw ParamError(grid.fullName("min_positions") + ": must be >= 2");

  ParamReader vi = p.child("value_iteration");
  vi.get("gamma", out.value_iteration.gamma);
  vi.get("tolerance", out.value_iteration.tolerance);
  vi.get("max_iterations", out.value_iteration.max_iterations);
  vi.rejectUnknown();
  out.value_iteration.validate();
  ParamReader reach = p.child("reach");
  reach.get("goal_threshold_px", out.reach.goal_threshold_px);
  reach.get("max_steps", out.reach.max_steps);
  reach.get("max_misses", out.reach.max_misses);
  reach.get("still_px", out.reach.still_px);
  reach.rejectUnknown();
  ParamReader controller = p.child("controller");
  controller.get("damping", out.reach.controller.damping);
  controller.get("max_joint_step", out.reach.controller.max_joint_step);
  controller.rejectUnknown();
  out.reach.validate();

  p.get("step_timeout", out.step_timeout);
  p.get("collision_timeout", out.collision_timeout);
  if (!(out.step_timeout > 0)) throw ParamError(p.fullName("step_timeout") + ": must be > 0 s");
  if (!(out.collision_timeout >= 0)) throw ParamError(p.fullName("collision_timeout") + ": must be >= 0 s");
  p.get("model_path", out.model_path);
  p.get("load_model", out.load_model);
  return out;
}

std::unique_ptr<planning::GridPlanner> loadPlanner(const PlannerParams& params, std::string& message) {
  try {
    const planning::PlannerModel model = planning::loadPlannerModel(params.load_model);
    const std::string mismatch = planning::gridMismatch(model.grid, params.m1, params.m2,
                                                        params.fixed_grid ? &*params.fixed_grid : nullptr);
    if (!mismatch.empty()) throw planning::PlannerModelFileError(params.load_model, mismatch);
    auto planner = std::make_unique<planning::GridPlanner>(model.grid, params.value_iteration);
    for (const auto& [cell, action] : model.blocked) planner->block(cell, action);
    message = "loaded the planner model " + params.load_model + ": " + std::to_string(model.grid.m1) + " x " +
              std::to_string(model.grid.m2) + " cells, " + std::to_string(model.blocked.size()) + " blocked transitions";
    return planner;
  } catch (const std::exception& e) {
    message = e.what();
    return nullptr;
  }
}

void savePlanner(const planning::GridPlanner& planner, const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  planning::savePlannerModel({planner.grid(), planner.blockedTransitions()}, path);
}

std::unique_ptr<planning::GridPlanner> makePlanner(const PlannerParams& params, const std::vector<Eigen::Vector2d>& seen,
                                                   std::string& why) {
  try {
    if (params.fixed_grid) return std::make_unique<planning::GridPlanner>(*params.fixed_grid, params.value_iteration);
    if (static_cast<int>(seen.size()) < params.min_positions) {
      why = "no grid yet: " + std::to_string(seen.size()) + " body positions seen, " +
            std::to_string(params.min_positions) + " needed (learn first, load a planner model, or give grid/extent)";
      return nullptr;
    }
    return std::make_unique<planning::GridPlanner>(
        planning::gridOverPositions(seen, params.m1, params.m2, params.margin_px), params.value_iteration);
  } catch (const std::exception& e) {
    why = std::string("no grid: ") + e.what();
    return nullptr;
  }
}

RosReachArm::RosReachArm(ros::NodeHandle& nh, const PlannerParams& params, const std::atomic<bool>& stop)
    : params_(params), steps_(stop), bodies_(stop), collisions_(stop) {
  command_pub_ = nh.advertise<MotorCommand>("arm/command", 10);
  // A bad step or body is refused as if it never came: the goal waiting for it times out.
  step_sub_ = nh.subscribe<StepResult>("arm/step", 50, refusingBad<StepResult>("reach", "arm/step", [this](const StepResultConstPtr& m) {
    if (m->id > highest_answered_) highest_answered_ = m->id;
    steps_.put(m->id, m);
  }));
  body_sub_ = nh.subscribe<BodyObservation>("body/tracked", 50, refusingBad<BodyObservation>(
      "reach", "body/tracked", [this](const BodyObservationConstPtr& m) { bodies_.put(m->id, m); }));
  collision_sub_ = nh.subscribe<CollisionState>("collision_state", 50,
                                                [this](const CollisionStateConstPtr& m) { collisions_.put(m->id, m); });
}

void RosReachArm::wakeAll() {
  steps_.wakeAll();
  bodies_.wakeAll();
  collisions_.wakeAll();
}

planning::ReachObservation RosReachArm::observeNow() {
  planning::ReachObservation o;
  for (int k = 0; k < 3 && !o.found; ++k) o = command(Eigen::Vector2d::Zero(), true);
  return o;
}

planning::ReachObservation RosReachArm::move(const Eigen::Vector2d& dq) { return command(dq, false); }

planning::ReachObservation RosReachArm::command(const Eigen::Vector2d& dq, bool zero) {
  if (!armConnected()) throw std::runtime_error("nobody subscribes to arm/command: is the arm (simulator) running?");
  MotorCommandPtr cmd = boost::make_shared<MotorCommand>();
  cmd->header.stamp = ros::Time::now();
  next_id_ = std::max(next_id_, highest_answered_ + 1);
  cmd->id = next_id_++;
  cmd->mode = MotorCommand::RELATIVE;
  cmd->q = {dq[0], dq[1]};
  command_pub_.publish(MotorCommandConstPtr(cmd));
  const std::string what = " for command " + std::to_string(cmd->id) + " within " + std::to_string(params_.step_timeout) + " s";
  const StepResultConstPtr step = steps_.take(cmd->id, params_.step_timeout);
  if (!step || step->q_after.size() != 2) throw std::runtime_error("no arm/step with 2 joints" + what);
  if (!step->accepted) throw std::runtime_error("the arm refused command " + std::to_string(cmd->id) + ": " + step->reason);
  const BodyObservationConstPtr body = bodies_.take(cmd->id, params_.step_timeout);
  if (!body) throw std::runtime_error("no body/tracked" + what + ": is the body tracker running with a model?");
  planning::ReachObservation o;
  o.found = body->found;
  o.body_px = Eigen::Vector2d(body->position.x, body->position.y);
  o.q = Eigen::Vector2d(step->q_after[0], step->q_after[1]);
  features_.clear();
  // Without a collision learner (none publishes collision_state) vision alone decides; see PlannerParams.
  const CollisionStateConstPtr state =
      collision_sub_.getNumPublishers() > 0 ? collisions_.take(cmd->id, params_.collision_timeout) : nullptr;
  if (state && state->assessed) {
    const bool static_model = state->responsible_model < state->model_names.size() &&
                              state->model_names[state->responsible_model] == "static";
    // Collision-relevant features recognised count as well (the paper's switch); the reach loop still switches
    // only a transition that left the body in its cell.
    o.blocked = state->blocked || static_model || state->collision;
    for (const geometry_msgs::Point& p : state->collision_features) features_.emplace_back(p.x, p.y);
  } else if (!zero && o.found) {
    o.blocked = (o.body_px - last_px_).norm() < params_.reach.still_px;
  }
  if (o.found) last_px_ = o.body_px;
  return o;
}

ReachFeedback toFeedbackMessage(const planning::ReachFeedback& feedback) {
  ReachFeedback m;
  m.position = point(feedback.position);
  m.step = static_cast<std::uint32_t>(feedback.step);
  m.value = feedback.value;
  return m;
}

void toResultMessage(const planning::ReachResult& result, ReachResult& msg) {
  msg.success = result.success;
  msg.steps = static_cast<std::uint32_t>(result.steps);
  msg.blocked = static_cast<std::uint32_t>(result.blocked);
  msg.reason = result.reason;
  msg.path.clear();
  for (const Eigen::Vector2d& p : result.path) msg.path.push_back(point(p));
}

ImagePathPtr toPathMessage(const std::vector<Eigen::Vector2d>& path, const Eigen::Vector2d& target, bool done,
                           bool success, const std::string& frame_id) {
  ImagePathPtr m = boost::make_shared<ImagePath>();
  m->header.stamp = ros::Time::now();
  m->header.frame_id = frame_id;
  m->target = point(target);
  for (const Eigen::Vector2d& p : path) m->points.push_back(point(p));
  m->done = done;
  m->success = success;
  return m;
}

sensor_msgs::ImageConstPtr toDebugImage(const sensor_msgs::Image& image, const planning::GridPlanner& planner,
                                        const planning::ReachDrawing& drawing, std::string& why) {
  why = imageProblem(image, nullptr);  // cv_bridge trusts width, height and step: a short buffer would be overread
  if (!why.empty()) return nullptr;
  try {
    const cv_bridge::CvImageConstPtr rgb = cv_bridge::toCvCopy(image, sensor_msgs::image_encodings::RGB8);
    return cv_bridge::CvImage(image.header, sensor_msgs::image_encodings::RGB8, planning::drawReach(rgb->image, planner, drawing))
        .toImageMsg();
  } catch (const std::exception& e) {
    why = e.what();
    return nullptr;
  }
}

visualization_msgs::MarkerArrayPtr plannerMarkers(const planning::GridPlanner& planner,
                                                  const std::vector<Eigen::Vector2d>& path,
                                                  const Eigen::Vector2d& target, const sensor_msgs::CameraInfo& info) {
  const double fx = info.K[0], fy = info.K[4];
  auto onPlane = [&](const Eigen::Vector2d& px) { return onImagePlane(info, px); };
  auto marker = [&](const char* ns, int type, double scale, float r, float g, float b) {
    visualization_msgs::Marker m;
    m.header = info.header;
    m.header.stamp = ros::Time::now();
    m.ns = ns;
    m.type = type;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.scale.x = m.scale.y = m.scale.z = scale;
    m.color.r = r;
    m.color.g = g;
    m.color.b = b;
    m.color.a = 1.0f;
    return m;
  };
  const planning::ImageGrid& grid = planner.grid();
  const Eigen::Vector2d size = grid.cellSize();
  visualization_msgs::Marker value = marker("value", visualization_msgs::Marker::CUBE_LIST, 0.0, 0, 0, 0);
  value.scale.x = 0.9 * size.x() / fx;
  value.scale.y = 0.9 * size.y() / fy;
  value.scale.z = 0.001;
  value.color.a = 0.5f;
  visualization_msgs::Marker policy = marker("policy", visualization_msgs::Marker::LINE_LIST, 0.001, 0.2f, 0.2f, 1.0f);
  const double worst = -1.0 / (1.0 - planner.config().gamma);  // V of a cell that never reaches the target
  const bool solved = planner.target().has_value();
  for (int cell = 0; cell < grid.cellCount() && solved; ++cell) {
    const Eigen::Vector2d c = grid.centre(cell);
    value.points.push_back(onPlane(c));
    std_msgs::ColorRGBA colour;
    const double near = std::clamp(1.0 - planner.value(cell) / worst, 0.0, 1.0);  // 1 at the target
    colour.r = static_cast<float>(1.0 - near);
    colour.g = static_cast<float>(near);
    colour.a = 0.5f;
    value.colors.push_back(colour);
    if (const std::optional<planning::Action> a = planner.greedy(cell)) {
      const Eigen::Vector2d to = grid.centre(*planning::neighbour(grid, cell, *a));
      policy.points.push_back(onPlane(c));
      policy.points.push_back(onPlane(c + 0.4 * (to - c)));
    }
  }
  visualization_msgs::Marker blocked = marker("blocked", visualization_msgs::Marker::LINE_LIST, 0.003, 1.0f, 0.1f, 0.1f);
  for (const auto& [cell, action] : planner.blockedTransitions()) {
    const std::optional<int> beyond = planning::neighbour(grid, cell, action);
    if (!beyond) continue;  // a border: nothing to draw
    const Eigen::Vector2d c = grid.centre(cell);
    const Eigen::Vector2d to = c + 0.5 * (grid.centre(*beyond) - c);
    const Eigen::Vector2d across(-(to - c).y() * size.x() / std::max(1e-9, (to - c).norm()) * 0.5,
                                 (to - c).x() * size.y() / std::max(1e-9, (to - c).norm()) * 0.5);
    blocked.points.push_back(onPlane(to - across));
    blocked.points.push_back(onPlane(to + across));
  }
  visualization_msgs::Marker line = marker("path", visualization_msgs::Marker::LINE_STRIP, 0.002, 0.0f, 0.8f, 0.0f);
  for (const Eigen::Vector2d& p : path) line.points.push_back(onPlane(p));
  visualization_msgs::Marker goal = marker("target", visualization_msgs::Marker::SPHERE, 0.01, 0.0f, 0.0f, 0.0f);
  goal.pose.position = onPlane(target);
  visualization_msgs::MarkerArrayPtr array = boost::make_shared<visualization_msgs::MarkerArray>();
  for (visualization_msgs::Marker* m : {&value, &policy, &blocked, &line, &goal}) {
    // rviz refuses list markers without points: such a marker is deleted instead.
    const bool list = m->type != visualization_msgs::Marker::SPHERE;
    if (list && m->points.empty()) m->action = visualization_msgs::Marker::DELETE;
    array->markers.push_back(*m);
  }
  return array;
}

}  // namespace visual_collision_learning

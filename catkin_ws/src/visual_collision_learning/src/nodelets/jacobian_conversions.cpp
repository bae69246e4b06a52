#include "jacobian_conversions.h"

#include <string>

namespace visual_collision_learning {

void toMessage(const jacobian::JacobianGrid& grid, JacobianGrid& msg) {
  const jacobian::JacobianGridSpec& spec = grid.spec();
  msg.n1 = static_cast<std::uint32_t>(spec.n1);
  msg.n2 = static_cast<std::uint32_t>(spec.n2);
  msg.q_min = {spec.q_min[0], spec.q_min[1]};
  msg.q_max = {spec.q_max[0], spec.q_max[1]};
  const std::size_t n = grid.cells().size();
  msg.J.resize(4 * n);
  msg.valid.resize(n);
  msg.residual_rms_px.resize(n);
  msg.samples.resize(n);
  msg.condition.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const jacobian::JacobianCell& c = grid.cells()[k];
    for (int r = 0; r < 2; ++r) {
      for (int col = 0; col < 2; ++col) msg.J[4 * k + 2 * r + col] = c.J(r, col);
    }
    msg.valid[k] = c.valid ? 1 : 0;
    msg.residual_rms_px[k] = c.residual_rms_px;
    msg.samples[k] = static_cast<std::uint32_t>(c.samples);
    msg.condition[k] = c.condition;
  }
}

jacobian::JacobianGrid fromMessage(const JacobianGrid& msg) {
  jacobian::JacobianGridSpec spec;
  spec.n1 = static_cast<int>(msg.n1);
  spec.n2 = static_cast<int>(msg.n2);
  spec.q_min = Eigen::Vector2d(msg.q_min[0], msg.q_min[1]);
  spec.q_max = Eigen::Vector2d(msg.q_max[0], msg.q_max[1]);
  spec.validate();
  const std::size_t n = static_cast<std::size_t>(spec.cellCount());
  if (msg.J.size() != 4 * n || msg.valid.size() != n || msg.residual_rms_px.size() != n || msg.samples.size() != n ||
      msg.condition.size() != n) {
    throw std::invalid_argument("JacobianGrid message: arrays do not hold " + std::to_string(n) + " cells");
  }
  jacobian::JacobianGrid grid(spec);
  for (int i = 0; i < spec.n1; ++i) {
    for (int j = 0; j < spec.n2; ++j) {
      const std::size_t k = static_cast<std::size_t>(spec.index(i, j));
      jacobian::JacobianCell c;
      c.J << msg.J[4 * k], msg.J[4 * k + 1], msg.J[4 * k + 2], msg.J[4 * k + 3];
      c.valid = msg.valid[k] != 0;
      c.residual_rms_px = msg.residual_rms_px[k];
      c.samples = static_cast<int>(msg.samples[k]);
      c.condition = msg.condition[k];
      grid.setCell(i, j, c);
    }
  }
  return grid;
}

void toMessage(const jacobian::JacobianPredictionRecord& prediction, JacobianPrediction& msg) {
  msg.q = {prediction.q[0], prediction.q[1]};
  msg.dq = {prediction.dq[0], prediction.dq[1]};
  msg.dx_observed = {prediction.dx_observed[0], prediction.dx_observed[1]};
  msg.dx_batch = {prediction.dx_batch[0], prediction.dx_batch[1]};
  msg.dx_online = {prediction.dx_online[0], prediction.dx_online[1]};
  msg.assigned = prediction.assigned;
}

jacobian::JacobianPredictionRecord fromMessage(const JacobianPrediction& msg) {
  jacobian::JacobianPredictionRecord prediction;
  prediction.q = Eigen::Vector2d(msg.q[0], msg.q[1]);
  prediction.dq = Eigen::Vector2d(msg.dq[0], msg.dq[1]);
  prediction.dx_observed = Eigen::Vector2d(msg.dx_observed[0], msg.dx_observed[1]);
  prediction.dx_batch = Eigen::Vector2d(msg.dx_batch[0], msg.dx_batch[1]);
  prediction.dx_online = Eigen::Vector2d(msg.dx_online[0], msg.dx_online[1]);
  prediction.assigned = msg.assigned;
  return prediction;
}

geometry_msgs::Point onImagePlane(const sensor_msgs::CameraInfo& info, const Eigen::Vector2d& px) {
  geometry_msgs::Point p;
  p.x = (px.x() - info.K[2]) / info.K[0];
  p.y = (px.y() - info.K[5]) / info.K[4];
  p.z = 1.0;
  return p;
}

void toMessage(const std::vector<jacobian::JacobianArrow>& arrows, const sensor_msgs::CameraInfo& info,
               const ros::Time& stamp, visualization_msgs::MarkerArray& msg) {
  auto onPlane = [&](const Eigen::Vector2d& px) { return onImagePlane(info, px); };
  msg.markers.clear();
  for (const jacobian::JacobianArrow& arrow : arrows) {
    const bool q1 = arrow.joint == 0;
    visualization_msgs::Marker m;
    m.header.frame_id = info.header.frame_id;
    m.header.stamp = stamp;
    m.ns = q1 ? "jacobian_q1" : "jacobian_q2";
    m.id = arrow.cell;
    m.type = visualization_msgs::Marker::ARROW;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.points = {onPlane(arrow.from_px), onPlane(arrow.to_px)};
    m.scale.x = 0.003;
    m.scale.y = 0.006;
    m.scale.z = 0.006;
    m.color.r = q1 ? 1.0f : 0.1f;
    m.color.g = q1 ? 0.2f : 0.9f;
    m.color.b = 0.1f;
    m.color.a = 1.0f;
    msg.markers.push_back(m);
  }
}

}  // namespace visual_collision_learning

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

}  // namespace visual_collision_learning

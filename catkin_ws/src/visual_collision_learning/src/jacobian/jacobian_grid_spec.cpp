#include "visual_collision_learning/jacobian/jacobian_grid_spec.h"

#include "visual_collision_learning/jacobian/config_error.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace visual_collision_learning {
namespace jacobian {

void JacobianGridSpec::validate() const {
  // A grid of more than a million cells is not a joint-space grid but a typo; it also keeps n1 * n2 in an int.
  constexpr int kMaxNodes = 1000;
  if (n1 < 2 || n1 > kMaxNodes) throw ConfigError("jacobian_grid.n1", mustBe("in [2, 1000]", n1));
  if (n2 < 2 || n2 > kMaxNodes) throw ConfigError("jacobian_grid.n2", mustBe("in [2, 1000]", n2));
  for (int k = 0; k < 2; ++k) {
    const std::string index = "[" + std::to_string(k) + "]";
    if (!std::isfinite(q_min[k])) throw ConfigError("jacobian_grid.q_min" + index, mustBe("finite [rad]", q_min[k]));
    if (!std::isfinite(q_max[k])) throw ConfigError("jacobian_grid.q_max" + index, mustBe("finite [rad]", q_max[k]));
    if (!(q_max[k] > q_min[k])) {
      throw ConfigError("jacobian_grid.q_max" + index,
                        mustBe("> q_min" + index + " = " + std::to_string(q_min[k]) + " [rad]", q_max[k]));
    }
  }
}

Eigen::Vector2d JacobianGridSpec::step() const {
  return {(q_max[0] - q_min[0]) / (n1 - 1), (q_max[1] - q_min[1]) / (n2 - 1)};
}

Eigen::Vector2d JacobianGridSpec::nodePosture(int i, int j) const {
  if (i < 0 || i >= n1 || j < 0 || j >= n2) {
    throw std::out_of_range("JacobianGridSpec::nodePosture: cell (" + std::to_string(i) + ", " + std::to_string(j) +
                            ") is outside the " + std::to_string(n1) + " x " + std::to_string(n2) + " grid");
  }
  const Eigen::Vector2d s = step();
  return {q_min[0] + i * s[0], q_min[1] + j * s[1]};
}

bool JacobianGridSpec::contains(const Eigen::Vector2d& q) const {
  return q[0] >= q_min[0] && q[0] <= q_max[0] && q[1] >= q_min[1] && q[1] <= q_max[1];
}

}  // namespace jacobian
}  // namespace visual_collision_learning

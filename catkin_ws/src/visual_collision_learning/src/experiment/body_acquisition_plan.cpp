#include "visual_collision_learning/experiment/body_acquisition_plan.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace visual_collision_learning {
namespace experiment {

void BodyAcquisitionParams::validate() const {
  if (poses < 1 || poses > 100000) throw std::invalid_argument("poses: must be in [1, 100000], got " + std::to_string(poses));
  for (int i = 0; i < 2; ++i) {
    if (!std::isfinite(q_min[i]) || !std::isfinite(q_max[i]) || !(q_min[i] < q_max[i])) {
      throw std::invalid_argument("q_min/q_max[" + std::to_string(i) + "]: need finite q_min < q_max");
    }
  }
  if (!(min_step > 0) || !(max_step >= min_step) || max_step > 0.5) {
    throw std::invalid_argument("min_step/max_step: need 0 < min_step <= max_step <= 0.5 rad");
  }
  for (int i = 0; i < 2; ++i) {
    if (q_max[i] - q_min[i] <= 2 * max_step) throw std::invalid_argument("max_step: larger than half the joint range");
  }
}

std::vector<BodyProbe> makeBodyAcquisitionPlan(const BodyAcquisitionParams& params) {
  params.validate();
  std::mt19937 rng(params.seed);
  auto unit = [&rng]() { return static_cast<double>(rng()) / 4294967296.0; };  // [0, 1)
  std::vector<BodyProbe> plan;
  plan.reserve(params.poses);
  for (int k = 0; k < params.poses; ++k) {
    BodyProbe probe;
    for (int i = 0; i < 2; ++i) {
      const double lo = params.q_min[i] + params.max_step, hi = params.q_max[i] - params.max_step;
      probe.posture[i] = lo + unit() * (hi - lo);
    }
    const double angle = 2.0 * M_PI * unit();
    const double length = params.min_step + unit() * (params.max_step - params.min_step);
    probe.displacement = Eigen::Vector2d(std::cos(angle), std::sin(angle)) * length;
    plan.push_back(probe);
  }
  return plan;
}

}  // namespace experiment
}  // namespace visual_collision_learning

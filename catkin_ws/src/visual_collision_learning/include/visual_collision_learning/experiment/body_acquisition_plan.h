#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

namespace visual_collision_learning {
namespace experiment {

/// One probe of the body acquisition phase: go to `posture`, then command the small `displacement`.
struct BodyProbe {
  Eigen::Vector2d posture;       ///< [rad]
  Eigen::Vector2d displacement;  ///< [rad]
};

struct BodyAcquisitionParams {
  int poses = 116;                   ///< P, the paper's count; >= 1
  std::uint32_t seed = 1;
  std::array<double, 2> q_min{{0.0, 0.872664625997}};  ///< [rad]
  std::array<double, 2> q_max{{0.872664625997, 2.617993877991}};
  double min_step = 0.0349;          ///< smallest |dq| of a probe [rad] (2 deg)
  double max_step = 0.0873;          ///< largest |dq| of a probe [rad] (5 deg)

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// P random postures (uniform over the joint range, kept far enough from the limits that the probe stays
/// inside) with one random small displacement each, in a random direction. Same seed, same plan:
/// std::mt19937 with integer draws only, mapped to [0, 1) by hand, so every machine draws alike.
std::vector<BodyProbe> makeBodyAcquisitionPlan(const BodyAcquisitionParams& params);

}  // namespace experiment
}  // namespace visual_collision_learning

#include "visual_collision_learning/experiment/obstacle_layout.h"

#include "visual_collision_learning/common/config_error.h"
#include "visual_collision_learning/sim/arm_kinematics.h"

#include <cmath>

namespace visual_collision_learning {
namespace experiment {

Eigen::Vector2d postureAtFraction(const JointLimits& limits, const Eigen::Vector2d& fraction) {
  for (int i = 0; i < 2; ++i) {
    if (!(fraction[i] >= 0.0 && fraction[i] <= 1.0)) {
      throw ConfigError("place[" + std::to_string(i) + "]", mustBe("a fraction of the joint range in [0, 1]", fraction[i]));
    }
  }
  return limits.q_min + fraction.cwiseProduct(limits.q_max - limits.q_min);
}

ObstaclePlacement boxBesideLink2(const sim::SceneConfig& scene, const Eigen::Vector2d& q_touch, double along,
                                 double gap_m, const Eigen::Vector3d& size, const std::string& name, double yaw) {
  if (!(size.minCoeff() > 0)) throw ConfigError("box_size", "must be > 0 m on every axis");
  if (!(along > 0 && along <= 1)) throw ConfigError("along", mustBe("in (0, 1]", along));
  if (!(gap_m >= 0)) throw ConfigError("gap", mustBe(">= 0 m", gap_m));
  if (!(std::abs(yaw) <= 0.5 * M_PI + 1e-9)) throw ConfigError("yaw", mustBe("in [-pi/2, pi/2] rad", yaw));
  const sim::ArmKinematics kinematics(scene.arm);
  const sim::ArmPoses poses = kinematics.poses(q_touch);
  // Half the turned box's extent across the link: its nearest corner is then gap_m from the link's side.
  const double across = 0.5 * (size.x() * std::abs(std::sin(yaw)) + size.y() * std::abs(std::cos(yaw)));
  const double offset = 0.5 * scene.arm.link_width[1] + gap_m + across;
  const Eigen::Vector3d centre = poses.link2 * Eigen::Vector3d(along * scene.arm.link_length[1], offset, 0.0);
  ObstaclePlacement box;
  box.name = name;
  box.position = Eigen::Vector3d(centre.x(), centre.y(), scene.background.z + 0.5 * size.z());
  box.yaw = q_touch[0] + q_touch[1] + yaw;
  box.size = size;
  return box;
}

ObstaclePlacement testBoxAt(const sim::SceneConfig& scene, const Eigen::Vector2d& q_touch, const std::string& name) {
  const sim::TestBoxConfig& b = scene.test_box;
  return boxBesideLink2(scene, q_touch, b.along, b.gap, b.size, name, b.yaw);
}

}  // namespace experiment
}  // namespace visual_collision_learning

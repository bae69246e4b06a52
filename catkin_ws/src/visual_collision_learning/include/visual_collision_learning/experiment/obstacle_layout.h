#pragma once

#include "visual_collision_learning/experiment/ports.h"
#include "visual_collision_learning/sim/scene_config.h"

#include <Eigen/Core>

#include <string>

namespace visual_collision_learning {
namespace experiment {

/// q_min + fraction ⊙ (q_max - q_min) [rad]: a posture given in the arm's own joint range, so that a place
/// defined this way suits every arm. @throws ConfigError when a fraction is outside [0, 1].
Eigen::Vector2d postureAtFraction(const JointLimits& limits, const Eigen::Vector2d& fraction);

/// A box standing on the table beside link 2 at posture q_touch: aligned with the link, its near face `gap_m`
/// from the link's counter-clockwise side (+y of link 2's frame, the side that +q2 turns towards), centred at
/// `along` (fraction of link 2's length from joint 2). From q_touch, increasing q2 drives link 2 into it.
/// `yaw` turns the box about z from the link's direction; the gap is then to its nearest corner's line.
/// @throws ConfigError for a non-positive size, `along` outside (0, 1], a negative gap or |yaw| > pi/2.
ObstaclePlacement boxBesideLink2(const sim::SceneConfig& scene, const Eigen::Vector2d& q_touch, double along,
                                 double gap_m, const Eigen::Vector3d& size, const std::string& name, double yaw = 0.0);

/// The scene's test box (scene.test_box: size, yaw, along, gap) beside link 2 at posture q_touch.
ObstaclePlacement testBoxAt(const sim::SceneConfig& scene, const Eigen::Vector2d& q_touch, const std::string& name);

}  // namespace experiment
}  // namespace visual_collision_learning

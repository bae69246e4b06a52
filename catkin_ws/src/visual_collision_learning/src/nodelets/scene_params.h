#pragma once

#include "param_reader.h"

#include "visual_collision_learning/Obstacle.h"
#include "visual_collision_learning/sim/scene_config.h"

#include <geometry_msgs/Pose.h>

namespace visual_collision_learning {

/// Reads a scene (config/scenes/*.yaml, loaded into the reader's namespace) over the defaults.
/// Throws ParamError on a wrong type or an unknown key; range checks are sim::validate's job.
sim::SceneConfig readScene(ParamReader& params);

sim::Box boxFromMsg(const Obstacle& msg);
Obstacle boxToMsg(const sim::Box& box);
geometry_msgs::Pose poseToMsg(const Eigen::Isometry3d& pose);
Eigen::Isometry3d poseFromMsg(const geometry_msgs::Pose& msg);

}  // namespace visual_collision_learning

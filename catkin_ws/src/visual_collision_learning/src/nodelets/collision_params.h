#pragma once

#include "param_reader.h"

#include "visual_collision_learning/collision/collision_learner.h"

namespace visual_collision_learning {

/// Reads the collision learner's config (config/experiment.yaml, collision_learner:) over the core's defaults:
/// switcher, blocked, local_motion, filter, scene_memory, memory, paper, consistent, recognizers. Throws ParamError on a wrong
/// type or an unknown key; range checks are CollisionLearnerConfig::validate's job.
collision::CollisionLearnerConfig readCollisionLearnerConfig(ParamReader& params);

/// The step pairing's parameters: max_joint_step [rad], in (0, 3.2) (a larger command repositions the arm and is
/// assessed by no model), and stamp_tolerance [s], in [0, 10) (a camera's latency on a real arm). Throws ParamError.
void readStepPairing(ParamReader& params, double& max_probe_step, double& stamp_tolerance);

}  // namespace visual_collision_learning

#pragma once

#include "param_reader.h"

#include "visual_collision_learning/collision/collision_learner.h"

namespace visual_collision_learning {

/// Reads the collision learner's config (config/experiment.yaml, collision_learner:) over the core's defaults:
/// switcher, blocked, local_motion, filter, memory, paper, consistent, recognizers. Throws ParamError on a wrong
/// type or an unknown key; range checks are CollisionLearnerConfig::validate's job.
collision::CollisionLearnerConfig readCollisionLearnerConfig(ParamReader& params);

}  // namespace visual_collision_learning

#pragma once

#include "param_reader.h"

#include "visual_collision_learning/collision/collision_learner.h"

namespace visual_collision_learning {

/// Reads the collision learner's config (config/experiment.yaml, collision_learner:) over the core's defaults:
/// switcher, blocked, local_motion, filter, scene_memory, memory, paper, consistent, geometric, recognizers. Throws ParamError on a wrong
/// type or an unknown key; range checks are CollisionLearnerConfig::validate's job.
collision::CollisionLearnerConfig readCollisionLearnerConfig(ParamReader& params);

/// The step pairing's parameters: max_joint_step [rad], in (0, 3.2) (a larger command repositions the arm and is
/// assessed by no model), and stamp_tolerance [s], in [0, 10) (a camera's latency on a real arm). Throws ParamError.
void readStepPairing(ParamReader& params, double& max_probe_step, double& stamp_tolerance);

/// The nodelet's own parameters beside the core config: learning, the step pairing, and its files (paths empty:
/// not read or not written). Throws ParamError.
struct CollisionLearnerNodeParams {
  collision::CollisionLearnerConfig config;
  double max_probe_step = 0.2, stamp_tolerance = 0.0;
  std::string noise_store_path, memory_path, load_memory, geometry_path, load_geometry;
  bool replay_switches = false;
};
CollisionLearnerNodeParams readCollisionLearnerNodeParams(ParamReader& params);

/// The learner's model files, the memory and the contact geometry: each read from its load path and written to its
/// save path when it changed. A missing file is a warning (the learner starts empty); a file that cannot be read is
/// an error and is left as it is: this run does not write over it.
class CollisionLearnerFiles {
 public:
  CollisionLearnerFiles(const CollisionLearnerNodeParams& params, const std::string& node_name);
  void load(collision::CollisionLearner& learner);
  /// Writes what changed since the last save (or load); errors are logged, the learner keeps its models.
  void save(const collision::CollisionLearner& learner);

 private:
  std::string name_, load_memory_, load_geometry_, memory_path_, geometry_path_;
  std::uint64_t memory_revision_ = 0, geometry_revision_ = 0;  // of what was last loaded or saved
};

}  // namespace visual_collision_learning

#include "collision_params.h"

namespace visual_collision_learning {

collision::CollisionLearnerConfig readCollisionLearnerConfig(ParamReader& p) {
  collision::CollisionLearnerConfig c;
  ParamReader switcher = p.child("switcher");
  switcher.get("sigma_px", c.switcher.sigma_px);
  switcher.get("account_threshold_px", c.switcher.account_threshold_px);
  switcher.get("max_models", c.switcher.max_models);
  switcher.rejectUnknown();
  ParamReader blocked = p.child("blocked");
  blocked.get("min_expected_motion_px", c.blocked.min_expected_motion_px);
  blocked.get("max_still_fraction", c.blocked.max_still_fraction);
  blocked.get("still_px", c.blocked.still_px);
  blocked.rejectUnknown();
  ParamReader local = p.child("local_motion");
  local.get("radius_px", c.local_motion.radius_px);
  local.get("min_matches", c.local_motion.min_matches);
  local.get("veto_min_matches", c.local_motion.veto_min_matches);
  local.get("veto_fraction", c.local_motion.veto_fraction);
  local.rejectUnknown();
  ParamReader filter = p.child("filter");
  filter.get("noise_distance", c.filter.noise_distance);
  filter.get("spatial_gate", c.filter.spatial_gate);
  filter.get("near_body_px", c.filter.near_body_px);
  filter.get("min_size_px", c.filter.min_size_px);
  filter.get("body_distance", c.filter.body_distance);
  filter.rejectUnknown();
  ParamReader memory = p.child("memory");
  memory.get("dedup_distance", c.memory.dedup_distance);
  memory.get("dedup_px", c.memory.dedup_px);
  memory.get("max_entries", c.memory.max_entries);
  memory.rejectUnknown();
  ParamReader paper = p.child("paper");
  paper.get("match_distance", c.paper.match_distance);
  paper.get("ratio", c.paper.ratio);
  paper.get("min_matches", c.paper.min_matches);
  paper.rejectUnknown();
  ParamReader consistent = p.child("consistent");
  consistent.get("match_distance", c.consistent.match_distance);
  consistent.get("ratio", c.consistent.ratio);
  consistent.get("near_body_px", c.consistent.near_body_px);
  consistent.get("max_size_ratio", c.consistent.max_size_ratio);
  consistent.get("min_matches", c.consistent.min_matches);
  consistent.rejectUnknown();
  ParamReader scene = p.child("scene_memory");
  scene.get("enabled", c.scene_memory.enabled);
  scene.get("seen_px", c.scene_memory.seen_px);
  scene.get("distance", c.scene_memory.distance);
  scene.get("per_place", c.scene_memory.per_place);
  scene.rejectUnknown();
  p.get("recognizers", c.recognizers);
  p.get("emerged_since_last_move", c.emerged_since_last_move);
  p.get("emerged_every_step", c.emerged_every_step);
  c.validate();
  return c;
}

void readStepPairing(ParamReader& p, double& max_probe_step, double& stamp_tolerance) {
  p.get("max_joint_step", max_probe_step);
  if (!(max_probe_step > 0 && max_probe_step < 3.2)) throw ParamError(p.fullName("max_joint_step") + ": in (0, 3.2) rad");
  p.get("stamp_tolerance", stamp_tolerance);
  if (!(stamp_tolerance >= 0 && stamp_tolerance < 10)) throw ParamError(p.fullName("stamp_tolerance") + ": must be in [0, 10) s");
}

}  // namespace visual_collision_learning

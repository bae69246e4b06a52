#include "collision_params.h"

#include <ros/console.h>

#include <filesystem>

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
  // One group for the geometric recogniser: what it learns and how it recognises share min_height_m and the
  // body point's depth window.
  ParamReader geometric = p.child("geometric");
  geometric.get("table_stride_px", c.geometric_learning.table_stride_px);
  geometric.get("table_tolerance_m", c.geometric_learning.table_tolerance_m);
  geometric.get("min_height_m", c.geometric.min_height_m);
  c.geometric_learning.min_height_m = c.geometric.min_height_m;
  geometric.get("static_px", c.geometric_learning.static_px);
  geometric.get("static_distance", c.geometric_learning.static_distance);
  geometric.get("static_fraction", c.geometric_learning.static_fraction);
  geometric.get("cluster_link_m", c.geometric_learning.cluster_link_m);
  geometric.get("min_features", c.geometric_learning.min_features);
  geometric.get("min_frames", c.geometric_learning.min_frames);
  geometric.get("body_depth_radius_px", c.geometric.body_depth_radius_px);
  c.geometric_learning.body_depth_radius_px = c.geometric.body_depth_radius_px;
  geometric.get("match_distance", c.geometric.match_distance);
  geometric.get("ratio", c.geometric.ratio);
  geometric.get("ransac_iterations", c.geometric.ransac_iterations);
  geometric.get("inlier_m", c.geometric.inlier_m);
  geometric.get("min_inliers", c.geometric.min_inliers);
  geometric.get("max_tilt_deg", c.geometric.max_tilt_deg);
  geometric.get("contact_distance_m", c.geometric.contact_distance_m);
  geometric.rejectUnknown();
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

CollisionLearnerNodeParams readCollisionLearnerNodeParams(ParamReader& p) {
  CollisionLearnerNodeParams n;
  n.config = readCollisionLearnerConfig(p);
  p.get("learning", n.config.learning);
  readStepPairing(p, n.max_probe_step, n.stamp_tolerance);
  p.get("noise_store_path", n.noise_store_path);
  p.get("memory_path", n.memory_path);
  p.get("load_memory", n.load_memory);
  p.get("geometry_path", n.geometry_path);
  p.get("load_geometry", n.load_geometry);
  p.get("replay_learning_switches", n.replay_switches);
  return n;
}

void readStepPairing(ParamReader& p, double& max_probe_step, double& stamp_tolerance) {
  p.get("max_joint_step", max_probe_step);
  if (!(max_probe_step > 0 && max_probe_step < 3.2)) throw ParamError(p.fullName("max_joint_step") + ": in (0, 3.2) rad");
  p.get("stamp_tolerance", stamp_tolerance);
  if (!(stamp_tolerance >= 0 && stamp_tolerance < 10)) throw ParamError(p.fullName("stamp_tolerance") + ": must be in [0, 10) s");
}

CollisionLearnerFiles::CollisionLearnerFiles(const CollisionLearnerNodeParams& params, const std::string& node_name)
    : name_(node_name),
      load_memory_(params.load_memory),
      load_geometry_(params.load_geometry),
      memory_path_(params.memory_path),
      geometry_path_(params.geometry_path) {}

void CollisionLearnerFiles::load(collision::CollisionLearner& learner) {
  const auto read = [this](const std::string& path, std::string& save_path, const char* what, auto load) {
    if (path.empty()) return;
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {  // e.g. a models folder made before the file existed: nothing to keep
      ROS_WARN("%s: no %s at '%s': starting with an empty one", name_.c_str(), what, path.c_str());
      return;
    }
    try {
      load(path);
    } catch (const std::exception& e) {
      ROS_ERROR("%s: %s; starting with an empty %s (the file is left as it is)", name_.c_str(), e.what(), what);
      if (save_path == path) save_path.clear();
    }
  };
  read(load_memory_, memory_path_, "memory", [&learner](const std::string& f) { learner.loadMemory(f); });
  read(load_geometry_, geometry_path_, "contact geometry", [&learner](const std::string& f) { learner.loadGeometry(f); });
  memory_revision_ = learner.memory().revision();
  geometry_revision_ = learner.geometry().revision;
}

void CollisionLearnerFiles::save(const collision::CollisionLearner& learner) {
  const auto write = [this](std::uint64_t revision, std::uint64_t& saved, const std::string& path, auto save) {
    if (revision == saved || path.empty()) return;
    try {
      ROS_INFO("%s: wrote %s to %s", name_.c_str(), save(path).c_str(), path.c_str());
      saved = revision;
    } catch (const std::exception& e) {
      ROS_ERROR("%s: %s", name_.c_str(), e.what());
    }
  };
  write(learner.memory().revision(), memory_revision_, memory_path_, [&learner](const std::string& path) {
    learner.saveMemory(path);
    return std::to_string(learner.memory().size()) + " collision-relevant features";
  });
  write(learner.geometry().revision, geometry_revision_, geometry_path_, [&learner](const std::string& path) {
    learner.saveGeometry(path);
    return "the contact geometry (" + std::to_string(learner.geometry().obstacle.size()) + " obstacle features, " +
           std::to_string(learner.geometry().locus.size()) + " contact postures)";
  });
}

}  // namespace visual_collision_learning

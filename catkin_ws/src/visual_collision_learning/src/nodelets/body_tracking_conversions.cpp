#include "body_tracking_conversions.h"

#include <cmath>
#include <filesystem>

namespace visual_collision_learning {

void saveBodyModel(const vision::BodyModel& model, const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  model.save(path);
}

vision::BodyLocalizationParams readBodyLocalizationParams(ParamReader p) {
  vision::BodyLocalizationParams l;
  p.get("ratio", l.ratio);
  p.get("max_descriptor_distance", l.max_descriptor_distance);
  p.get("vote_radius_px", l.vote_radius_px);
  p.get("vote_angle_deg", l.vote_angle_deg);
  p.get("inlier_px", l.inlier_px);
  p.get("min_votes", l.min_votes);
  p.get("max_scale_change", l.max_scale_change);
  p.rejectUnknown();
  l.validate();
  return l;
}

vision::BodyModelLearnerConfig readBodyModelLearnerConfig(ParamReader p, const vision::BodyLocalizationParams& localization) {
  vision::BodyModelLearnerConfig c;
  c.localization = localization;
  p.get("min_frames", c.min_frames);
  p.get("min_alignment_inliers", c.min_alignment_inliers);
  p.get("min_support", c.min_support);
  p.get("max_entries", c.max_entries);
  p.rejectUnknown();
  c.validate();
  return c;
}

std::string readBodyTopic(ParamReader& p) {
  std::string source = "tracked";
  p.get("body_source", source);
  if (source == "tracked") return "body/tracked";
  if (source == "cluster") return "body";
  throw ParamError(p.fullName("body_source") + ": must be tracked or cluster, got '" + source + "'");
}

void toMessage(const vision::TrackedBody& body, double processing_ms, BodyObservation& msg) {
  msg.found = body.found;
  msg.reason = body.reason;
  msg.position.x = body.position.x;
  msg.position.y = body.position.y;
  msg.position.z = 0.0;
  msg.members.assign(body.members.begin(), body.members.end());
  msg.displacement.x = body.displacement.x;
  msg.displacement.y = body.displacement.y;
  msg.displacement.z = 0.0;
  msg.mean_displacement = std::hypot(body.displacement.x, body.displacement.y);
  msg.matched = static_cast<std::uint32_t>(body.votes);
  msg.unmatched = 0;
  msg.unmatched_indices.clear();
  msg.matcher = "tracked";
  msg.processing_ms = processing_ms;
  msg.confidence = body.confidence;
}

}  // namespace visual_collision_learning

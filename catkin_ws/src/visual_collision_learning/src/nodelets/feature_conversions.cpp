#include "feature_conversions.h"

#include <cmath>
#include <string>

namespace visual_collision_learning {

void toMessage(const vision::FeatureSet& features, FeatureFrame& msg) {
  msg.keypoints.resize(features.size());
  for (std::size_t i = 0; i < features.size(); ++i) {
    const vision::Keypoint& k = features.keypoints[i];
    Keypoint& m = msg.keypoints[i];
    m.x = k.x;
    m.y = k.y;
    m.size = k.size;
    m.angle = k.angle;
    m.response = k.response;
    m.octave = k.octave;
  }
  msg.descriptor_size = features.descriptors.empty() ? vision::kDescriptorSize : features.descriptors.cols;
  msg.descriptors.resize(features.descriptors.total());
  if (!features.descriptors.empty()) {
    const cv::Mat d = features.descriptors.isContinuous() ? features.descriptors : features.descriptors.clone();
    std::copy_n(d.ptr<float>(0), d.total(), msg.descriptors.begin());
  }
}

vision::FeatureSet fromMessage(const FeatureFrame& msg) {
  vision::FeatureSet features;
  const std::size_t n = msg.keypoints.size();
  if (n > 0 && msg.descriptor_size != static_cast<std::uint32_t>(vision::kDescriptorSize)) {
    // Another extractor's descriptors (ORB, SURF-64) would be matched against SIFT's models: not comparable.
    throw std::invalid_argument("FeatureFrame: descriptor_size is " + std::to_string(msg.descriptor_size) +
                                ", SIFT's is " + std::to_string(vision::kDescriptorSize));
  }
  if (msg.descriptors.size() != n * msg.descriptor_size) {
    throw std::invalid_argument("FeatureFrame: " + std::to_string(msg.descriptors.size()) + " descriptor values for " +
                                std::to_string(n) + " keypoints of width " + std::to_string(msg.descriptor_size));
  }
  features.keypoints.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Keypoint& m = msg.keypoints[i];
    if (!(std::isfinite(m.x) && std::isfinite(m.y) && std::isfinite(m.size) && std::isfinite(m.angle) &&
          std::isfinite(m.response))) {
      throw std::invalid_argument("FeatureFrame: keypoint " + std::to_string(i) + " holds a non-finite value");
    }
    features.keypoints[i] = vision::Keypoint{m.x, m.y, m.size, m.angle, m.response, m.octave};
  }
  for (std::size_t i = 0; i < msg.descriptors.size(); ++i) {
    if (!std::isfinite(msg.descriptors[i])) {
      throw std::invalid_argument("FeatureFrame: descriptor value " + std::to_string(i) + " (keypoint " +
                                  std::to_string(i / msg.descriptor_size) + ") is not finite");
    }
  }
  if (n > 0) {
    features.descriptors = cv::Mat(static_cast<int>(n), static_cast<int>(msg.descriptor_size), CV_32F);
    std::copy(msg.descriptors.begin(), msg.descriptors.end(), features.descriptors.ptr<float>(0));
  } else {
    features.descriptors = cv::Mat(0, vision::kDescriptorSize, CV_32F);
  }
  return features;
}

void toMessage(const vision::BodyResult& body, BodyObservation& msg) {
  msg.found = body.found;
  msg.reason = body.reason;
  msg.position.x = body.position.x;
  msg.position.y = body.position.y;
  msg.position.z = 0.0;
  msg.members.assign(body.member_indices.begin(), body.member_indices.end());
  msg.mean_displacement = body.mean_displacement_norm_px;
  msg.displacement.x = body.mean_displacement_px.x;
  msg.displacement.y = body.mean_displacement_px.y;
  msg.displacement.z = 0.0;
  msg.matched = static_cast<std::uint32_t>(body.matched_count);
  msg.unmatched = static_cast<std::uint32_t>(body.unmatched_count);
  msg.unmatched_indices.assign(body.unmatched_after_indices.begin(), body.unmatched_after_indices.end());
  msg.confidence = body.found ? 1.0 : 0.0;  // the motion cluster has no graded support
}

void toMessage(const vision::ProbeDetection& detection, BodyObservation& msg) {
  toMessage(detection.body, msg);
  msg.matcher = detection.matcher;
  msg.processing_ms = detection.processing_ms;
}

vision::StepInfo toStepInfo(const StepResult& msg) {
  vision::StepInfo step;
  step.id = msg.id;
  step.stamp_ns = static_cast<std::int64_t>(msg.header.stamp.toNSec());
  step.accepted = msg.accepted && msg.q_before.size() == 2 && msg.q_after.size() == 2;
  if (step.accepted) {
    step.q_before = Eigen::Vector2d(msg.q_before[0], msg.q_before[1]);
    step.q_after = Eigen::Vector2d(msg.q_after[0], msg.q_after[1]);
    step.dq_commanded = msg.dq_commanded.size() == 2 ? Eigen::Vector2d(msg.dq_commanded[0], msg.dq_commanded[1])
                                                     : Eigen::Vector2d(step.q_after - step.q_before);
  }
  return step;
}

void toMessage(const vision::ProbeDetection& detection, FeatureMatches& msg) {
  msg.matcher = detection.matcher;
  msg.before_indices.clear();
  msg.after_indices.clear();
  for (const vision::Match& match : detection.body.matches) {
    msg.before_indices.push_back(static_cast<std::uint32_t>(match.before));
    msg.after_indices.push_back(static_cast<std::uint32_t>(match.after));
  }
}

FeatureMatchesPtr toMatchesMessage(const vision::ProbeDetection& detection, const std_msgs::Header& after,
                                   std::uint32_t id, std::int64_t before_stamp_ns) {
  FeatureMatchesPtr msg = boost::make_shared<FeatureMatches>();
  msg->header = after;
  msg->id = id;
  msg->before_stamp.fromNSec(static_cast<std::uint64_t>(before_stamp_ns));
  toMessage(detection, *msg);
  return msg;
}

std::vector<vision::Match> fromMessage(const FeatureMatches& msg) {
  if (msg.before_indices.size() != msg.after_indices.size()) {
    throw std::invalid_argument("FeatureMatches: " + std::to_string(msg.before_indices.size()) +
                                " before indices for " + std::to_string(msg.after_indices.size()) + " after indices");
  }
  std::vector<vision::Match> matches(msg.before_indices.size());
  for (std::size_t i = 0; i < matches.size(); ++i) {
    matches[i].before = static_cast<int>(msg.before_indices[i]);
    matches[i].after = static_cast<int>(msg.after_indices[i]);
  }
  return matches;
}

vision::BodyDetectorConfig readBodyDetectorConfig(ParamReader& p) {
  vision::BodyDetectorConfig config;
  ParamReader matching = p.child("matching");
  config.matching = readMatchParams(matching, config.matching);
  ParamReader ms = p.child("mean_shift");
  std::string kernel = config.mean_shift.kernel == vision::MeanShiftKernel::kFlat ? "flat" : "gaussian";
  ms.get("kernel", kernel);
  if (kernel != "flat" && kernel != "gaussian") throw ParamError(ms.fullName("kernel") + ": must be flat or gaussian");
  config.mean_shift.kernel = kernel == "flat" ? vision::MeanShiftKernel::kFlat : vision::MeanShiftKernel::kGaussian;
  ms.get("displacement_bandwidth_px", config.mean_shift.displacement_bandwidth_px);
  ms.get("position_bandwidth_px", config.mean_shift.position_bandwidth_px);
  ms.get("gaussian_support", config.mean_shift.gaussian_support);
  ms.get("max_iterations", config.mean_shift.max_iterations);
  ms.get("convergence_tolerance", config.mean_shift.convergence_tolerance);
  ms.get("merge_distance", config.mean_shift.merge_distance);
  ms.rejectUnknown();
  p.get("min_cluster_size", config.min_cluster_size);
  p.get("min_motion_px", config.min_motion_px);
  p.get("motion_gate_px", config.motion_gate_px);
  config.validate();
  return config;
}

vision::BodyProbeDetectorConfig readBodyProbeDetectorConfig(ParamReader& p) {
  vision::BodyProbeDetectorConfig config;
  config.primary = readBodyDetectorConfig(p);
  for (ParamReader& other : p.list("compare_matchers")) {
    vision::BodyDetectorConfig c = config.primary;
    c.matching = readMatchParams(other, vision::MatchParams());  // the defaults, not the main matcher's
    c.validate();
    config.compare.push_back(c);
  }
  p.get("max_joint_step", config.max_joint_step_rad);
  const double max_step = config.max_joint_step_rad;
  if (!(max_step > 0 && max_step <= M_PI)) throw ParamError(p.fullName("max_joint_step") + ": must be in (0, pi] rad");
  return config;
}

vision::MatchParams readMatchParams(ParamReader& p, vision::MatchParams m) {
  std::string strategy = vision::toString(m.strategy);
  p.get("strategy", strategy);
  m.strategy = vision::parseMatchStrategy(strategy);
  p.get("ratio", m.ratio);
  p.get("search_radius_px", m.search_radius_px);
  p.get("max_displacement_px", m.max_displacement_px);
  p.get("consistency_check", m.consistency_check);
  p.get("consistency_radius_px", m.consistency_radius_px);
  p.get("consistency_min_neighbours", m.consistency_min_neighbours);
  p.get("consistency_tolerance_px", m.consistency_tolerance_px);
  p.get("guided", m.guided);
  p.get("guided_neighbourhood_px", m.guided_neighbourhood_px);
  p.get("guided_min_neighbours", m.guided_min_neighbours);
  p.get("guided_radius_px", m.guided_radius_px);
  p.get("guided_max_distance", m.guided_max_distance);
  p.rejectUnknown();
  return m;
}

vision::NoiseFeatureCollectorConfig readNoiseCollectorConfig(ParamReader& p) {
  vision::NoiseFeatureCollectorConfig c;
  p.get("noise_store_path", c.path);
  p.get("save_every", c.save_every);
  ParamReader limits = p.child("noise_store");
  int max_entries = static_cast<int>(c.limits.max_entries);
  limits.get("max_entries", max_entries);
  if (max_entries < 0) throw ParamError(limits.fullName("max_entries") + ": must be >= 0 (0: unbounded)");
  c.limits.max_entries = static_cast<std::size_t>(max_entries);
  limits.get("dedup_px", c.limits.dedup_px);
  limits.get("dedup_distance", c.limits.dedup_distance);
  limits.rejectUnknown();
  c.validate();
  return c;
}

}  // namespace visual_collision_learning

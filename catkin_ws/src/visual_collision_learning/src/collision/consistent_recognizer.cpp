#include "visual_collision_learning/collision/consistent_recognizer.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "visual_collision_learning/collision/config_error.h"

namespace visual_collision_learning {
namespace collision {

void ConsistentRecognizerConfig::validate() const {
  if (!(match_distance > 0.0 && match_distance <= 1e4)) {
    throw ConfigError("collision.consistent.match_distance", mustBe("in (0, 1e4]", match_distance));
  }
  if (!(ratio > 0.0 && ratio <= 1.0)) throw ConfigError("collision.consistent.ratio", mustBe("in (0, 1]", ratio));
  if (!(near_body_px > 0.0 && near_body_px <= 1e5)) {
    throw ConfigError("collision.consistent.near_body_px", mustBe("in (0, 1e5]", near_body_px));
  }
  if (!(max_size_ratio >= 1.0 && max_size_ratio <= 100.0)) {
    throw ConfigError("collision.consistent.max_size_ratio", mustBe("in [1, 100]", max_size_ratio));
  }
  if (min_matches < 1 || min_matches > 1000000) {
    throw ConfigError("collision.consistent.min_matches", mustBe("in [1, 1000000]", min_matches));
  }
}

ConsistentRecognizer::ConsistentRecognizer(std::shared_ptr<const CollisionFeatureMemory> memory,
                                           const ConsistentRecognizerConfig& config)
    : memory_(std::move(memory)), config_(config) {
  config_.validate();
  if (!memory_) throw std::invalid_argument("ConsistentRecognizer: the collision feature memory is null");
}

std::string ConsistentRecognizer::name() const { return "consistent"; }

Recognition ConsistentRecognizer::recognize(const vision::FeatureSet& frame, const RecognitionContext& context) {
  const std::string bad = frame.validationError();
  if (!bad.empty()) throw std::invalid_argument("ConsistentRecognizer::recognize: " + bad);
  if (context.body_known && !context.body_px.allFinite()) {
    throw std::invalid_argument("ConsistentRecognizer::recognize: the body position is not finite");
  }
  Recognition r;
  r.recognizer = name();
  if (memory_->empty()) {
    r.reason = "the collision feature memory is empty: nothing to recognise";
    return r;
  }
  if (!context.body_known) {
    r.reason = "the body position is unknown: no match can be related to the arm";
    return r;
  }

  // Near the body: only these keypoints are matched at all.
  const double near2 = config_.near_body_px * config_.near_body_px;
  std::vector<int> near;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const vision::Keypoint& k = frame.keypoints[i];
    if ((Eigen::Vector2d(k.x, k.y) - context.body_px).squaredNorm() <= near2) near.push_back(static_cast<int>(i));
  }
  if (!index_.isCurrent(*memory_)) index_ = MemoryIndex(*memory_);
  const std::vector<MemoryMatch> matches = index_.match(frame, near, config_.match_distance, config_.ratio);

  // Scale agreement.
  std::vector<MemoryMatch> scaled;
  for (const MemoryMatch& m : matches) {
    const double s_k = frame.keypoints[static_cast<std::size_t>(m.feature)].size;
    const double s_m = memory_->entries()[static_cast<std::size_t>(m.memory)].keypoint.size;
    if (!(s_k > 0.0 && s_m > 0.0)) continue;
    if (std::max(s_k / s_m, s_m / s_k) <= config_.max_size_ratio) scaled.push_back(m);
  }
  // One memory entry counts once: the keypoint of least distance keeps it.
  std::sort(scaled.begin(), scaled.end(), [](const MemoryMatch& a, const MemoryMatch& b) {
    return a.memory != b.memory ? a.memory < b.memory
                                : (a.distance != b.distance ? a.distance < b.distance : a.feature < b.feature);
  });
  std::vector<MemoryMatch> unique;
  for (const MemoryMatch& m : scaled) {
    if (unique.empty() || unique.back().memory != m.memory) unique.push_back(m);
  }
  std::sort(unique.begin(), unique.end(),
            [](const MemoryMatch& a, const MemoryMatch& b) { return a.feature < b.feature; });

  for (const MemoryMatch& m : unique) {
    const vision::Keypoint& k = frame.keypoints[static_cast<std::size_t>(m.feature)];
    r.feature_indices.push_back(m.feature);
    r.positions_px.emplace_back(k.x, k.y);
    r.memory_indices.push_back(m.memory);
  }
  r.score = static_cast<double>(unique.size());
  r.collision = static_cast<int>(unique.size()) >= config_.min_matches;
  std::ostringstream why;
  why << near.size() << " keypoints within " << config_.near_body_px << " px of the body, " << matches.size()
      << " match the memory of " << memory_->size() << ", " << scaled.size() << " at an agreeing scale, "
      << unique.size() << " distinct entries (need " << config_.min_matches << ")";
  r.reason = why.str();
  return r;
}

}  // namespace collision
}  // namespace visual_collision_learning

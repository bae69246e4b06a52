#include "visual_collision_learning/collision/paper_recognizer.h"

#include <sstream>
#include <stdexcept>

#include "visual_collision_learning/collision/config_error.h"

namespace visual_collision_learning {
namespace collision {

void PaperRecognizerConfig::validate() const {
  if (!(match_distance > 0.0 && match_distance <= 1e4)) {
    throw ConfigError("collision.paper.match_distance", mustBe("in (0, 1e4]", match_distance));
  }
  if (!(ratio > 0.0 && ratio <= 1.0)) throw ConfigError("collision.paper.ratio", mustBe("in (0, 1]", ratio));
  if (min_matches < 1 || min_matches > 1000000) {
    throw ConfigError("collision.paper.min_matches", mustBe("in [1, 1000000]", min_matches));
  }
}

PaperRecognizer::PaperRecognizer(std::shared_ptr<const CollisionFeatureMemory> memory,
                                 const PaperRecognizerConfig& config)
    : memory_(std::move(memory)), config_(config) {
  config_.validate();
  if (!memory_) throw std::invalid_argument("PaperRecognizer: the collision feature memory is null");
}

std::string PaperRecognizer::name() const { return "paper"; }

Recognition PaperRecognizer::recognize(const vision::FeatureSet& frame, const RecognitionContext& /*context*/) {
  const std::string bad = frame.validationError();
  if (!bad.empty()) throw std::invalid_argument("PaperRecognizer::recognize: " + bad);
  Recognition r;
  r.recognizer = name();
  if (memory_->empty()) {
    r.reason = "the collision feature memory is empty: nothing to recognise";
    return r;
  }
  if (!index_.isCurrent(*memory_)) index_ = MemoryIndex(*memory_);
  for (const MemoryMatch& m : index_.match(frame, config_.match_distance, config_.ratio)) {
    const vision::Keypoint& k = frame.keypoints[static_cast<std::size_t>(m.feature)];
    r.feature_indices.push_back(m.feature);
    r.positions_px.emplace_back(k.x, k.y);
    r.memory_indices.push_back(m.memory);
  }
  r.score = static_cast<double>(r.feature_indices.size());
  r.collision = static_cast<int>(r.feature_indices.size()) >= config_.min_matches;
  std::ostringstream why;
  why << r.feature_indices.size() << " of " << frame.size() << " keypoints match the memory of " << memory_->size()
      << " (need " << config_.min_matches << ")";
  r.reason = why.str();
  return r;
}

}  // namespace collision
}  // namespace visual_collision_learning

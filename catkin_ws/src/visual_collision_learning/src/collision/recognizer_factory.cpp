#include "visual_collision_learning/collision/recognizer_factory.h"

#include "visual_collision_learning/collision/config_error.h"

namespace visual_collision_learning {
namespace collision {

std::vector<std::string> recognizerNames() { return {"paper", "consistent"}; }

std::unique_ptr<CollisionRecognizer> makeCollisionRecognizer(const std::string& name,
                                                             std::shared_ptr<const CollisionFeatureMemory> memory,
                                                             const PaperRecognizerConfig& paper,
                                                             const ConsistentRecognizerConfig& consistent) {
  if (name == "paper") return std::make_unique<PaperRecognizer>(std::move(memory), paper);
  if (name == "consistent") return std::make_unique<ConsistentRecognizer>(std::move(memory), consistent);
  throw ConfigError("collision.recognizers", "must be one of paper, consistent, got '" + name + "'");
}

}  // namespace collision
}  // namespace visual_collision_learning

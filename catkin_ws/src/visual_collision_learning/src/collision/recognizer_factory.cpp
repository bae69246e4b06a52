#include "visual_collision_learning/collision/recognizer_factory.h"

#include "visual_collision_learning/collision/config_error.h"

namespace visual_collision_learning {
namespace collision {

std::vector<std::string> recognizerNames() { return {"paper", "consistent", "geometric"}; }

std::unique_ptr<CollisionRecognizer> makeCollisionRecognizer(const std::string& name,
                                                             std::shared_ptr<const CollisionFeatureMemory> memory,
                                                             std::shared_ptr<const ContactGeometry> geometry,
                                                             const RecognizerConfigs& configs) {
  if (name == "paper") return std::make_unique<PaperRecognizer>(std::move(memory), configs.paper);
  if (name == "consistent") return std::make_unique<ConsistentRecognizer>(std::move(memory), configs.consistent);
  if (name == "geometric") return std::make_unique<GeometricRecognizer>(std::move(geometry), configs.geometric);
  throw ConfigError("collision.recognizers", "must be one of paper, consistent, geometric, got '" + name + "'");
}

}  // namespace collision
}  // namespace visual_collision_learning

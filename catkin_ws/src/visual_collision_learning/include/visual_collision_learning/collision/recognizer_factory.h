#pragma once

#include <memory>
#include <string>
#include <vector>

#include "visual_collision_learning/collision/collision_feature_memory.h"
#include "visual_collision_learning/collision/collision_recognizer.h"
#include "visual_collision_learning/collision/consistent_recognizer.h"
#include "visual_collision_learning/collision/paper_recognizer.h"

namespace visual_collision_learning {
namespace collision {

/// The names makeCollisionRecognizer() accepts: {"paper", "consistent"}.
std::vector<std::string> recognizerNames();

/// The recogniser called name over memory, configured by the config of its kind (the other is ignored).
/// @throws ConfigError naming "collision.recognizers" for an unknown name, or the field of the config out of
///         range; std::invalid_argument when memory is null.
std::unique_ptr<CollisionRecognizer> makeCollisionRecognizer(const std::string& name,
                                                             std::shared_ptr<const CollisionFeatureMemory> memory,
                                                             const PaperRecognizerConfig& paper,
                                                             const ConsistentRecognizerConfig& consistent);

}  // namespace collision
}  // namespace visual_collision_learning

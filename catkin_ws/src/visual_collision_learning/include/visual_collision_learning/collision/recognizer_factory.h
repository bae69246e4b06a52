#pragma once

#include <memory>
#include <string>
#include <vector>

#include "visual_collision_learning/collision/collision_feature_memory.h"
#include "visual_collision_learning/collision/collision_recognizer.h"
#include "visual_collision_learning/collision/consistent_recognizer.h"
#include "visual_collision_learning/collision/contact_geometry.h"
#include "visual_collision_learning/collision/geometric_recognizer.h"
#include "visual_collision_learning/collision/paper_recognizer.h"

namespace visual_collision_learning {
namespace collision {

/// The names makeCollisionRecognizer() accepts: {"paper", "consistent", "geometric"}.
std::vector<std::string> recognizerNames();

/// What each kind of recogniser is configured by.
struct RecognizerConfigs {
  PaperRecognizerConfig paper;
  ConsistentRecognizerConfig consistent;
  GeometricRecognizerConfig geometric;
};

/// The recogniser called name: "paper" and "consistent" over memory, "geometric" over geometry, each configured by
/// the config of its kind (the others are ignored).
/// @throws ConfigError naming "collision.recognizers" for an unknown name, or the field of the config out of
///         range; std::invalid_argument when the memory or geometry it reads is null.
std::unique_ptr<CollisionRecognizer> makeCollisionRecognizer(const std::string& name,
                                                             std::shared_ptr<const CollisionFeatureMemory> memory,
                                                             std::shared_ptr<const ContactGeometry> geometry,
                                                             const RecognizerConfigs& configs);

}  // namespace collision
}  // namespace visual_collision_learning

#pragma once

#include "visual_collision_learning/BodyObservation.h"
#include "visual_collision_learning/FeatureFrame.h"
#include "visual_collision_learning/vision/body_result.h"
#include "visual_collision_learning/vision/feature_set.h"

#include <stdexcept>

namespace visual_collision_learning {

/// FeatureFrame <-> vision::FeatureSet. The descriptors of the set share no memory with the message.
void toMessage(const vision::FeatureSet& features, FeatureFrame& msg);
/// Throws std::invalid_argument naming the inconsistency (descriptor count or width).
vision::FeatureSet fromMessage(const FeatureFrame& msg);

/// Fills a BodyObservation (all but header and id) from a body result.
void toMessage(const vision::BodyResult& body, BodyObservation& msg);

}  // namespace visual_collision_learning

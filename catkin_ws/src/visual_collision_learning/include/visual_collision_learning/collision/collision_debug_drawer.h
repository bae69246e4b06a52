#pragma once

#include "visual_collision_learning/collision/collision_learner.h"

#include <opencv2/core.hpp>

namespace visual_collision_learning {
namespace collision {

/// The after frame annotated like the paper's Figures 4 and 8 (colours R, G, B): emerged features red, those
/// dropped by the noise store or the spatial gate grey, memorised ones yellow, the collision features the
/// default (first) recogniser found magenta, the tracked body position green.
/// @param after_image CV_8UC3 (RGB) or CV_8UC1
/// @return a new CV_8UC3 RGB image. @throws std::invalid_argument on an empty image or another type, or when an
///         index of the report lies outside `after`.
cv::Mat drawCollisionDebugImage(const cv::Mat& after_image, const vision::FeatureSet& after, const StepReport& report);

}  // namespace collision
}  // namespace visual_collision_learning

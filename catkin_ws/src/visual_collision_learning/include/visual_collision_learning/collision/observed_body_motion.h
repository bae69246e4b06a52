#pragma once

#include <Eigen/Core>
#include <string>

#include "visual_collision_learning/vision/feature_matcher.h"
#include "visual_collision_learning/vision/feature_set.h"

namespace visual_collision_learning {
namespace collision {

/// The image motion of the body measured from the matches around its last known position.
struct BodyMotion {
  bool valid = false;                                         ///< enough matches were found
  Eigen::Vector2d displacement_px = Eigen::Vector2d::Zero();  ///< component-wise median [px]; zero when !valid
  int count = 0;                                              ///< matches whose before-keypoint was in the radius
  std::string reason;                                         ///< why not valid (empty when valid)
};

/// x(t + dt) - x(t) when the body detector finds no moving cluster (a blocked arm does not move): the
/// component-wise median of p_after - p_before over the accepted matches whose before-keypoint lies within
/// radius_px of x(t) (distance <= radius_px). The median ignores a minority of wrong matches.
/// @param matches accepted matches before -> after (vision::FeatureMatcher)
/// @param x_t the body position before the command [px]
/// @param radius_px > 0 [px]
/// @param min_matches >= 1: fewer matches in the radius give valid = false (never a made-up zero motion)
/// @throws std::invalid_argument when radius_px <= 0, min_matches < 1, x_t is not finite, or a match indexes
///         outside its frame.
BodyMotion observedBodyMotion(const vision::FeatureSet& before, const vision::FeatureSet& after,
                              const vision::MatchResult& matches, const Eigen::Vector2d& x_t, double radius_px,
                              int min_matches);

/// The motion of the matches around x(t) that moved as predicted: the component-wise median of p_after - p_before
/// over the accepted matches whose before-keypoint lies within radius_px of x_t and whose displacement is within
/// tolerance_px of expected_motion_px (<=). Valid when at least min_matches of them exist: evidence that the body
/// moved although the median of all matches around it (observedBodyMotion) was pulled to zero by the static
/// background there. count is the number of such matches, valid or not.
/// @throws std::invalid_argument when radius_px <= 0, tolerance_px < 0, min_matches < 1, an input is not finite,
///         or a match indexes outside its frame.
BodyMotion bodyMotionAsPredicted(const vision::FeatureSet& before, const vision::FeatureSet& after,
                                 const vision::MatchResult& matches, const Eigen::Vector2d& x_t, double radius_px,
                                 const Eigen::Vector2d& expected_motion_px, double tolerance_px, int min_matches);

}  // namespace collision
}  // namespace visual_collision_learning

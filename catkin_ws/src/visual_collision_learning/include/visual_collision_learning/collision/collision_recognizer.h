#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "visual_collision_learning/collision/depth_geometry.h"
#include "visual_collision_learning/vision/feature_set.h"

namespace visual_collision_learning {
namespace collision {

/// What a recogniser may know about the frame besides its features.
struct RecognitionContext {
  bool body_known = false;                            ///< body_px holds the body position in this frame
  Eigen::Vector2d body_px = Eigen::Vector2d::Zero();  ///< [px]
  /// The frame's depth, registered to its image (the geometric recogniser's); null when there is none.
  std::shared_ptr<const DepthImage> depth;
};

/// A recogniser's verdict on one frame (the collision_state message's "collision features present, where").
struct Recognition {
  std::string recognizer;                     ///< the recogniser's name()
  bool collision = false;                     ///< the frame holds collision-relevant features
  std::vector<int> feature_indices;           ///< the frame keypoints that count, ascending
  std::vector<Eigen::Vector2d> positions_px;  ///< their image positions [px], same order
  /// The memory entry each matched, same order (the geometric recogniser's: the obstacle feature of its contact
  /// geometry, not a memory entry).
  std::vector<int> memory_indices;
  /// Evidence for a collision, larger is stronger: the paper's and the consistent recogniser's, the number of
  /// keypoints that count (compare with their min_matches); the geometric one's, contact_distance_m minus the body
  /// point's distance to the contact locus [m] (a collision when >= 0).
  double score = 0.0;
  std::string reason;  ///< one sentence: why (not) a collision, with the numbers
};

/// Decides whether a frame holds collision-relevant features (paper §3.3-3.4, Table 1), against a
/// CollisionFeatureMemory the implementation was given. Implementations cache an index of the memory and rebuild
/// it when the memory changed, so recognize() is not const and an instance must not be shared between threads.
class CollisionRecognizer {
 public:
  /// Recognisers are owned through this interface.
  virtual ~CollisionRecognizer() = default;
  /// "paper", "consistent" or "geometric" (the names makeCollisionRecognizer accepts).
  virtual std::string name() const = 0;
  /// @throws std::invalid_argument when the frame is malformed (vision::FeatureSet::validationError()).
  virtual Recognition recognize(const vision::FeatureSet& frame, const RecognitionContext& context) = 0;
};

}  // namespace collision
}  // namespace visual_collision_learning

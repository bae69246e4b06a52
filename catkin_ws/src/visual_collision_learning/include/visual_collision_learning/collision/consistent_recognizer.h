#pragma once

#include <memory>

#include "visual_collision_learning/collision/collision_feature_memory.h"
#include "visual_collision_learning/collision/collision_recognizer.h"
#include "visual_collision_learning/collision/config_error.h"
#include "visual_collision_learning/collision/memory_index.h"

namespace visual_collision_learning {
namespace collision {

/// Parameters of ConsistentRecognizer.
struct ConsistentRecognizerConfig {
  /// Descriptor matching, as PaperRecognizerConfig: distance (descriptor units) in (0, 1e4], Lowe ratio in (0, 1].
  double match_distance = 200.0;
  double ratio = 0.8;
  /// Matched keypoints count only within near_body_px of the body position [px] (<=), in (0, 1e5].
  double near_body_px = 80.0;
  /// ... and when max(s_k / s_m, s_m / s_k) <= max_size_ratio for keypoint size s_k and the entry's size s_m,
  /// in [1, 100].
  double max_size_ratio = 1.6;
  /// A frame is a collision frame when at least this many keypoints survive, in [1, 1e6].
  int min_matches = 3;

  /// Throws ConfigError naming the first field out of range ("collision.consistent.<field>").
  void validate() const;
};

/// Our recogniser: the paper's descriptor matches, then checks that a true contact satisfies and a false alarm
/// usually does not.
///
/// - The body must be known and a matched keypoint must lie within near_body_px of it: a collision happens where
///   the arm is. A memorised obstacle texture seen while the arm is elsewhere (the paper recogniser's typical
///   false alarm) is rejected. Without a body position nothing can be checked and nothing is recognised.
/// - Scale agreement: SIFT's keypoint size follows the imaged size of the patch, which changes little between
///   learning and recognition (same camera, an obstacle moved by decimetres at metres of depth). A descriptor
///   that matches at a very different scale is another structure that happens to look alike.
/// - One memory entry counts once: a repeated texture matching one entry many times is one piece of evidence.
///   (The keypoint of least descriptor distance keeps the entry.)
/// - At least min_matches keypoints must survive.
///
/// Deliberately not checked: the memorised image position. The obstacle may stand elsewhere than during learning
/// (the second test set moves it 0.2 m), and its features move with it; gating on where they were learnt would
/// reject exactly those contacts. Checks relate the frame to the body instead.
///
/// Only keypoints within near_body_px of the body are matched at all (the others cannot survive), so a frame
/// costs MemoryIndex::match over the keypoints near the body, typically a tenth of the frame.
class ConsistentRecognizer : public CollisionRecognizer {
 public:
  /// @throws ConfigError when config is out of range; std::invalid_argument when memory is null.
  ConsistentRecognizer(std::shared_ptr<const CollisionFeatureMemory> memory,
                       const ConsistentRecognizerConfig& config = ConsistentRecognizerConfig());

  /// "consistent".
  std::string name() const override;
  /// An empty memory, or an unknown body position, recognises nothing and says so in reason.
  /// @throws std::invalid_argument when the frame is malformed or the body position is not finite.
  Recognition recognize(const vision::FeatureSet& frame, const RecognitionContext& context) override;

  /// The validated configuration.
  const ConsistentRecognizerConfig& config() const { return config_; }

 private:
  std::shared_ptr<const CollisionFeatureMemory> memory_;
  ConsistentRecognizerConfig config_;
  MemoryIndex index_;
};

}  // namespace collision
}  // namespace visual_collision_learning

#pragma once

#include <memory>

#include "visual_collision_learning/collision/collision_feature_memory.h"
#include "visual_collision_learning/collision/collision_recognizer.h"
#include "visual_collision_learning/collision/config_error.h"
#include "visual_collision_learning/collision/memory_index.h"

namespace visual_collision_learning {
namespace collision {

/// Parameters of PaperRecognizer.
struct PaperRecognizerConfig {
  /// A keypoint matches its nearest memory entry when closer than this (descriptor units), in (0, 1e4].
  double match_distance = 200.0;
  /// ... and nearer than ratio x the second nearest entry (Lowe 2004), in (0, 1].
  double ratio = 0.8;
  /// A frame is a collision frame when at least this many of its keypoints match, in [1, 1e6].
  int min_matches = 3;

  /// Throws ConfigError naming the first field out of range ("collision.paper.<field>").
  void validate() const;
};

/// The paper's recogniser (§3.3, Table 1): a frame holds collision-relevant features when at least min_matches
/// of its keypoints, anywhere in the frame, match a memory entry (MemoryIndex::match). It looks at descriptors
/// only, so any place of the scene that resembles a memorised one raises it.
/// Cost per frame: that of MemoryIndex::match over all N keypoints.
class PaperRecognizer : public CollisionRecognizer {
 public:
  /// @throws ConfigError when config is out of range; std::invalid_argument when memory is null.
  PaperRecognizer(std::shared_ptr<const CollisionFeatureMemory> memory,
                  const PaperRecognizerConfig& config = PaperRecognizerConfig());

  /// "paper".
  std::string name() const override;
  /// The context is not used. An empty memory recognises nothing and says so in reason.
  /// @throws std::invalid_argument when the frame is malformed.
  Recognition recognize(const vision::FeatureSet& frame, const RecognitionContext& context) override;

  /// The validated configuration.
  const PaperRecognizerConfig& config() const { return config_; }

 private:
  std::shared_ptr<const CollisionFeatureMemory> memory_;
  PaperRecognizerConfig config_;
  MemoryIndex index_;
};

}  // namespace collision
}  // namespace visual_collision_learning

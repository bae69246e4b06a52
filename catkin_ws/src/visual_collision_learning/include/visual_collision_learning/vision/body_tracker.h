#pragma once

#include "visual_collision_learning/vision/body_model.h"
#include "visual_collision_learning/vision/feature_set.h"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace visual_collision_learning {
namespace vision {

/// One command as the tracked point sees it (the `body/tracked` topic's content).
struct TrackedBody {
  bool found = false;        ///< the part was found in both frames
  std::string reason;        ///< why not, when not found
  cv::Point2d position;      ///< the reference point after the command [px]; set whenever the after frame had it
  cv::Point2d displacement;  ///< its motion across the command [px]; (0, 0) unless found
  double confidence = 0;     ///< the after frame's (BodyLocalization::confidence)
  std::vector<int> members;  ///< after-frame keypoints that voted for the point and agree, ascending
  int votes = 0;             ///< after-frame descriptor matches with the model
};

/// Follows a BodyModel's reference point across commands: each frame is localized once (the after frame of one
/// command is the before frame of the next), from that frame alone, so the point is known also where the arm did
/// not move and after any repositioning. Not thread-safe: the caller locks.
class BodyTracker {
 public:
  /// Localizations of this many recent frames are kept.
  static constexpr std::size_t kCachedFrames = 8;

  explicit BodyTracker(BodyModel model) : model_(std::move(model)) {}

  /// The model's part in the frame stamped `stamp_ns`, computed on first use.
  const BodyLocalization& localize(std::int64_t stamp_ns, const FeatureSet& frame);
  /// The command between the two frames. Never throws for bad data (see BodyModel::localize).
  TrackedBody track(std::int64_t before_stamp_ns, const FeatureSet& before, std::int64_t after_stamp_ns,
                    const FeatureSet& after);

  const BodyModel& model() const { return model_; }

 private:
  BodyModel model_;
  std::map<std::int64_t, BodyLocalization> cache_;
};

}  // namespace vision
}  // namespace visual_collision_learning

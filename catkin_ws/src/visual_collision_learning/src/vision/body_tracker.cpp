#include "visual_collision_learning/vision/body_tracker.h"

namespace visual_collision_learning {
namespace vision {

const BodyLocalization& BodyTracker::localize(std::int64_t stamp_ns, const FeatureSet& frame) {
  auto it = cache_.find(stamp_ns);
  if (it != cache_.end()) return it->second;
  it = cache_.emplace(stamp_ns, model_.localize(frame)).first;
  // Stamps grow with time: the smallest is the oldest frame.
  while (cache_.size() > kCachedFrames) {
    if (cache_.begin() == it) break;
    cache_.erase(cache_.begin());
  }
  return it->second;
}

TrackedBody BodyTracker::track(std::int64_t before_stamp_ns, const FeatureSet& before, std::int64_t after_stamp_ns,
                               const FeatureSet& after) {
  TrackedBody out;
  const BodyLocalization a = localize(after_stamp_ns, after);  // copies: the next call may evict
  const BodyLocalization b = localize(before_stamp_ns, before);
  out.votes = a.votes;
  if (!a.found) {
    out.reason = "not found after the command: " + a.reason;
    return out;
  }
  out.position = a.position;
  out.confidence = a.confidence;
  out.members = a.inlier_indices;
  if (!b.found) {
    out.reason = "not found before the command: " + b.reason;
    return out;
  }
  out.found = true;
  out.displacement = a.position - b.position;
  return out;
}

}  // namespace vision
}  // namespace visual_collision_learning

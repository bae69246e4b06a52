#pragma once

#include "visual_collision_learning/vision/feature_set.h"

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace visual_collision_learning {
namespace collision {

/// How a SceneMemory keeps what was seen where. Beyond the paper, which memorises the features that "emerge in this
/// new transition for the first time": a feature counts as seen before when one close to its descriptor was seen
/// within seen_px of its place in a frame the arm left freely.
struct SceneMemoryConfig {
  bool enabled = false;   ///< off: the paper's emerged features, no memory kept
  double seen_px = 3.0;      ///< [px], in (0, 50]
  double distance = 150.0;   ///< descriptor distance (SIFT units), in (0, 1e4]
  int per_place = 6;         ///< features kept per seen_px x seen_px cell (the newest), in [1, 1000]

  /// Throws ConfigError naming the first field out of range ("collision.scene_memory.<field>").
  void validate() const;
};

/// Every keypoint of the frames the arm left freely, by image position, bounded by per_place per cell of the
/// image: under 30 MB for a 640 x 480 camera (seen_px 3, per_place 6) whatever the run's length. With an arm that stops at the contact,
/// the frame at a blocked posture shows the box, the table and the arm as they were already seen; what is new there
/// is where arm and box meet. Not thread-safe.
class SceneMemory {
 public:
  /// @throws ConfigError when `config` is out of range.
  explicit SceneMemory(const SceneMemoryConfig& config = SceneMemoryConfig());

  /// Adds every keypoint of `frame`. @throws std::invalid_argument (adding nothing) when it is malformed.
  void add(const vision::FeatureSet& frame);
  /// Whether keypoint i of `frame` was seen before: a stored feature within seen_px with a descriptor within distance.
  /// @throws std::invalid_argument when i is out of range.
  bool seen(const vision::FeatureSet& frame, int i) const;

  std::size_t size() const { return size_; }
  std::size_t frames() const { return frames_; }
  const SceneMemoryConfig& config() const { return config_; }

 private:
  struct Entry {
    float x = 0, y = 0;
    std::array<std::uint8_t, vision::kDescriptorSize> descriptor{};  ///< SIFT's values are 0..255: 4x less memory
  };
  struct Place {
    std::vector<Entry> entries;
    std::size_t next = 0;  ///< the slot the next entry replaces once full
  };
  // Unsigned: cells left of or above the origin have negative cx, cy, and shifting a negative value is UB.
  std::int64_t key(long cx, long cy) const {
    const auto x = static_cast<std::uint64_t>(cx), y = static_cast<std::uint64_t>(cy);
    return static_cast<std::int64_t>((x << 32) ^ (y & 0xffffffffULL));
  }

  SceneMemoryConfig config_;
  std::unordered_map<std::int64_t, Place> places_;
  std::size_t size_ = 0, frames_ = 0;
};

}  // namespace collision
}  // namespace visual_collision_learning

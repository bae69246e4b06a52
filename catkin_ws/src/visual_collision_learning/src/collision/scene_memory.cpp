#include "visual_collision_learning/collision/scene_memory.h"

#include "visual_collision_learning/collision/config_error.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace visual_collision_learning {
namespace collision {

void SceneMemoryConfig::validate() const {
  const std::string p = "collision.scene_memory.";
  if (!(seen_px > 0 && seen_px <= 50)) throw ConfigError(p + "seen_px", mustBe("in (0, 50] px", seen_px));
  if (!(distance > 0 && distance <= 1e4)) throw ConfigError(p + "distance", mustBe("in (0, 1e4]", distance));
  if (!(per_place >= 1 && per_place <= 1000)) throw ConfigError(p + "per_place", mustBe("in [1, 1000]", per_place));
}

SceneMemory::SceneMemory(const SceneMemoryConfig& config) : config_(config) { config_.validate(); }

void SceneMemory::add(const vision::FeatureSet& frame) {
  const std::string bad = frame.validationError();
  if (!bad.empty()) throw std::invalid_argument("SceneMemory::add: " + bad);
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const vision::Keypoint& k = frame.keypoints[i];
    Place& place = places_[key(std::lround(std::floor(k.x / config_.seen_px)), std::lround(std::floor(k.y / config_.seen_px)))];
    Entry e;
    e.x = k.x;
    e.y = k.y;
    const float* d = frame.descriptors.ptr<float>(static_cast<int>(i));
    for (int c = 0; c < vision::kDescriptorSize; ++c) {
      e.descriptor[static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(std::lround(std::clamp(d[c], 0.0f, 255.0f)));
    }
    if (place.entries.size() < static_cast<std::size_t>(config_.per_place)) {
      place.entries.push_back(e);
      ++size_;
    } else {
      place.entries[place.next] = e;
      place.next = (place.next + 1) % place.entries.size();
    }
  }
  ++frames_;
}

bool SceneMemory::seen(const vision::FeatureSet& frame, int i) const {
  if (i < 0 || static_cast<std::size_t>(i) >= frame.size()) {
    throw std::invalid_argument("SceneMemory::seen: keypoint " + std::to_string(i) + " out of range");
  }
  const vision::Keypoint& k = frame.keypoints[static_cast<std::size_t>(i)];
  const float* d = frame.descriptors.ptr<float>(i);
  const double r2 = config_.seen_px * config_.seen_px, d2 = config_.distance * config_.distance;
  const long cx = std::lround(std::floor(k.x / config_.seen_px)), cy = std::lround(std::floor(k.y / config_.seen_px));
  for (long dy = -1; dy <= 1; ++dy) {
    for (long dx = -1; dx <= 1; ++dx) {
      auto it = places_.find(key(cx + dx, cy + dy));
      if (it == places_.end()) continue;
      for (const Entry& e : it->second.entries) {
        const double px = e.x - k.x, py = e.y - k.y;
        if (px * px + py * py > r2) continue;
        double sum = 0;
        for (int c = 0; c < vision::kDescriptorSize && sum < d2; ++c) {
          const double diff = e.descriptor[static_cast<std::size_t>(c)] - d[c];
          sum += diff * diff;
        }
        if (sum < d2) return true;
      }
    }
  }
  return false;
}

}  // namespace collision
}  // namespace visual_collision_learning

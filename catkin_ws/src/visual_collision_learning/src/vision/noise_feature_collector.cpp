#include "visual_collision_learning/vision/noise_feature_collector.h"

#include "visual_collision_learning/vision/config_error.h"

#include <algorithm>
#include <filesystem>

namespace visual_collision_learning {
namespace vision {

void NoiseFeatureCollectorConfig::validate() const {
  if (save_every < 0) throw ConfigError("save_every", mustBe(">= 0", save_every));
  if (!(limits.dedup_px >= 0 && limits.dedup_px <= 100)) throw ConfigError("noise_store.dedup_px", mustBe("in [0, 100] px", limits.dedup_px));
  if (!(limits.dedup_distance >= 0 && limits.dedup_distance <= 1e4)) {
    throw ConfigError("noise_store.dedup_distance", mustBe("in [0, 1e4]", limits.dedup_distance));
  }
  if (limits.max_entries > 10000000) throw ConfigError("noise_store.max_entries", mustBe("<= 1e7", limits.max_entries));
}

NoiseFeatureCollector::NoiseFeatureCollector(const NoiseFeatureCollectorConfig& config)
    : config_((config.validate(), config)), store_(config.limits) {}

void NoiseFeatureCollector::load(const std::string& path) {
  try {
    store_ = NoiseFeatureStore::load(path);
    store_.setLimits(config_.limits);
  } catch (...) {  // whatever went wrong, that file is not to be overwritten
    if (config_.path == path) writable_ = false;
    throw;
  }
}

bool NoiseFeatureCollector::add(const FeatureSet& after, const BodyResult& body) {
  if (!body.found) return false;
  store_.add(after, body.unmatched_after_indices);
  return ++bodies_found_ % std::max(config_.save_every, 1) == 0 && config_.save_every > 0;
}

void NoiseFeatureCollector::save() const {
  if (!saveEnabled() || store_.empty()) return;
  const std::filesystem::path parent = std::filesystem::path(config_.path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  store_.save(config_.path);
}

}  // namespace vision
}  // namespace visual_collision_learning

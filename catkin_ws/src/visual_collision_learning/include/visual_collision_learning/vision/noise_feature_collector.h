#pragma once

#include "visual_collision_learning/vision/body_result.h"
#include "visual_collision_learning/vision/feature_set.h"
#include "visual_collision_learning/vision/noise_feature_store.h"

#include <string>

namespace visual_collision_learning {
namespace vision {

/// Where and how often NoiseFeatureCollector saves its store.
struct NoiseFeatureCollectorConfig {
  std::string path;     ///< the store's file (NoiseFeatureStore::save); empty: never saved
  /// A save falls due after every this many bodies found, >= 0; 0 (the default): only when the caller saves
  /// (the body detector does at the end of each phase and when it is unloaded).
  int save_every = 0;
  NoiseStoreLimits limits;  ///< de-duplication and cap of the store

  /// Throws ConfigError naming "save_every" or "noise_store.<field>" when it is out of range.
  void validate() const;
};

/// Collects the paper's noise features (§3.3, the red circles of Fig. 2): the after-frame keypoints that found no
/// match while the arm moved freely and its body was found. Keeps them in a NoiseFeatureStore and says when it
/// is time to save it, so that a crash loses at most save_every bodies' worth. Not thread-safe: the caller locks.
class NoiseFeatureCollector {
 public:
  /// An empty store. @throws ConfigError when the config is out of range.
  explicit NoiseFeatureCollector(const NoiseFeatureCollectorConfig& config);

  /// Replaces the store with the one saved in `path`.
  /// @throws NoiseStoreFileError when it cannot be loaded: the store is left as it was, and if `path` is the save
  /// path saving is switched off for good, so that the file that failed to load is never overwritten.
  void load(const std::string& path);

  /// When body.found, appends after[body.unmatched_after_indices] to the store and counts the body.
  /// @return true when that count reached a multiple of save_every (a save is due); false otherwise.
  /// @throws std::invalid_argument when the frame is malformed or an index is out of range (nothing added).
  bool add(const FeatureSet& after, const BodyResult& body);

  /// Writes the store to the path (creating its folder), unless the path is empty, saving was switched off by
  /// load(), or the store is empty. @throws std::runtime_error naming the file when it cannot be written.
  void save() const;

  const NoiseFeatureStore& store() const { return store_; }
  /// False when save() writes nothing for want of a path or because load() failed on it.
  bool saveEnabled() const { return !config_.path.empty() && writable_; }
  int bodiesFound() const { return bodies_found_; }  ///< bodies counted by add()

 private:
  NoiseFeatureCollectorConfig config_;
  NoiseFeatureStore store_;
  bool writable_ = true;
  int bodies_found_ = 0;
};

}  // namespace vision
}  // namespace visual_collision_learning

#pragma once

#include "visual_collision_learning/vision/feature_set.h"

#include <opencv2/core.hpp>

#include <cstddef>
#include <cstdint>
#include <random>
#include <unordered_map>
#include <stdexcept>
#include <string>
#include <vector>

namespace visual_collision_learning {
namespace vision {

/// A noise store file could not be read: what() names the file and what is wrong with it.
class NoiseStoreFileError : public std::runtime_error {
 public:
  NoiseStoreFileError(const std::string& path, const std::string& problem)
      : std::runtime_error("noise feature store '" + path + "': " + problem), path_(path) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// What a NoiseFeatureStore keeps. Unbounded, one run kept every unmatched keypoint of every probe (95 MB): the
/// same unstable background keypoint, seen again and again at the same place, and more entries than the
/// filter needs.
struct NoiseStoreLimits {
  /// A feature is a duplicate of a stored one (and not added) when it lies within dedup_px [px] of it in the
  /// image and its descriptor within dedup_distance (descriptor units). dedup_px <= 0 (the default) disables it.
  double dedup_px = 0.0;
  double dedup_distance = 150.0;
  /// At most this many entries (0: unbounded). Beyond it, reservoir sampling (seeded, so the same run keeps the
  /// same entries) keeps a uniform sample of every non-duplicate feature offered, not just the first or last.
  std::size_t max_entries = 0;
  std::uint32_t seed = 1;
};

/// The descriptors (and keypoints) of features that failed to match during body detection, the red
/// circles of the paper's Fig. 2 (§3.3): later, features that emerge at a collision are compared with
/// these and discarded as noise when close to one.
///
/// File format (little-endian), version 2 (1 had a wrong FNV offset basis and is refused):
///   "VCLNOISE" (8 bytes), uint32 version, uint32 descriptor size (128), uint64 count,
///   count records of {float x, y, size, angle, response; int32 octave; float descriptor[128]},
///   uint64 FNV-1a checksum of all preceding bytes.
class NoiseFeatureStore {
 public:
  explicit NoiseFeatureStore(const NoiseStoreLimits& limits = NoiseStoreLimits());

  /// Offers features[indices[k]] for every k, under the limits (duplicates skipped, the cap kept by reservoir
  /// sampling). Throws std::invalid_argument (adding nothing) when the set is malformed or an index is out of range.
  void add(const FeatureSet& features, const std::vector<int>& indices);
  void clear();
  /// Applies new limits to what comes next (entries already stored stay).
  void setLimits(const NoiseStoreLimits& limits);
  const NoiseStoreLimits& limits() const { return limits_; }
  std::size_t offered() const { return offered_; }      ///< features offered to add() since construction or clear()
  std::size_t duplicates() const { return duplicates_; }  ///< of those, skipped as duplicates

  std::size_t size() const { return keypoints_.size(); }
  bool empty() const { return keypoints_.empty(); }
  const std::vector<Keypoint>& keypoints() const { return keypoints_; }
  const cv::Mat& descriptors() const { return descriptors_; }  ///< size() x 128, CV_32F

  /// Euclidean distance from `descriptor` (1 x 128 CV_32F) to the nearest stored descriptor; +infinity
  /// when the store is empty. Linear scan, O(size()). @throws std::invalid_argument on a bad shape/type.
  double nearestDistance(const cv::Mat& descriptor) const;
  /// True when some stored descriptor lies at distance < threshold (descriptor units). Stops at the first.
  bool isNoise(const cv::Mat& descriptor, double threshold) const;

  /// Writes to "<path>.tmp.<pid>" in the same directory, flushes and fsyncs it, then renames it over
  /// `path`, so a crash leaves either the old file or the new one. @throws std::runtime_error on failure.
  void save(const std::string& path) const;
  /// Reads a file written by save(). Never writes to it.
  /// @throws NoiseStoreFileError when it is missing, truncated, of another format/version, or corrupt.
  static NoiseFeatureStore load(const std::string& path);

 private:
  bool isDuplicate(const Keypoint& k, const float* descriptor) const;
  std::int64_t cellOf(float x, float y) const;
  void index(std::size_t entry);
  void unindex(std::size_t entry);

  NoiseStoreLimits limits_;
  std::vector<Keypoint> keypoints_;
  cv::Mat descriptors_;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells_;  // entries by image cell of dedup_px
  std::mt19937 rng_;
  std::size_t offered_ = 0, duplicates_ = 0, candidates_ = 0;
};

}  // namespace vision
}  // namespace visual_collision_learning

#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <deque>
#include <stdexcept>
#include <string>
#include <vector>

#include "visual_collision_learning/collision/config_error.h"
#include "visual_collision_learning/vision/feature_set.h"

namespace visual_collision_learning {
namespace collision {

/// A collision feature file could not be read: what() reads "collision feature file '<path>': <problem>".
class CollisionMemoryFileError : public std::runtime_error {
 public:
  CollisionMemoryFileError(const std::string& path, const std::string& problem)
      : std::runtime_error("collision feature file '" + path + "': " + problem), path_(path) {}
  /// The file that was refused.
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// Name and version written in (and required of) every file; the file's usual name under a run's models/.
constexpr const char* kCollisionFeatureFormat = "vcl_collision_features";
constexpr int kCollisionFeatureFormatVersion = 1;
constexpr const char* kCollisionFeatureFileName = "collision_features.yml";

/// One memorised collision-relevant feature (paper §3.3): an emerged SIFT feature of a blocked transition.
struct CollisionFeature {
  std::array<float, vision::kDescriptorSize> descriptor{};  ///< SIFT descriptor (descriptor units)
  vision::Keypoint keypoint;  ///< where it was seen: x, y [px], size [px], angle [deg], response, octave
  Eigen::Vector2d q = Eigen::Vector2d::Zero();        ///< posture of the blocked command [rad]
  Eigen::Vector2d dq = Eigen::Vector2d::Zero();       ///< the blocked command [rad]
  Eigen::Vector2d body_px = Eigen::Vector2d::Zero();  ///< body position x(t) at the time [px]

  /// Feature i of a frame with the given command and body position.
  /// @throws std::invalid_argument when the frame is malformed or i is outside it.
  static CollisionFeature fromFrame(const vision::FeatureSet& frame, int i, const Eigen::Vector2d& q,
                                    const Eigen::Vector2d& dq, const Eigen::Vector2d& body_px);
  /// Why the feature cannot be stored (a non-finite value), or empty.
  std::string validationError() const;
};

/// Parameters of CollisionFeatureMemory.
struct CollisionMemoryConfig {
  /// A new feature is a duplicate of an entry when its descriptor is at distance < dedup_distance (descriptor
  /// units) AND its image position within dedup_px [px] (<=) of that entry's: the same feature seen at the same
  /// place in another blocked step. dedup_distance in [0, 1e4] (0 disables de-duplication), dedup_px in [0, 1e5].
  double dedup_distance = 100.0;
  double dedup_px = 3.0;
  /// At most this many entries, in [1, 1e6]; when an add would exceed it the oldest entry is dropped first (the
  /// memory follows the latest contacts; entries are never reordered, so "oldest" is the front).
  int max_entries = 2000;

  /// Throws ConfigError naming the first field out of range ("collision.memory.<field>").
  void validate() const;
};

/// The memorised collision-relevant features, oldest first.
///
/// File format (text, YAML-readable), version 1:
/// \code
/// # visual_collision_learning collision-relevant features (paper Sec. 3.3) ...
/// format: vcl_collision_features
/// version: 1
/// descriptor_size: 128
/// count: 2
/// entries:
///   - {x: 101.5, y: 80.25, size: 3.2, angle: 12.5, response: 0.03, octave: 2, q: [0.1, 1.2], dq: [0.05, 0],
///      body: [100, 82], d: [0, 1, ... 128 floats]}        (one line per entry, oldest first)
/// checksum_fnv1a64: 0123456789abcdef
/// \endcode
/// Floats are printed with %.9g and doubles with %.17g (locale-independent), so load() gives them back bit for
/// bit. The checksum is the 64-bit FNV-1a of every byte before the "checksum_fnv1a64" line.
class CollisionFeatureMemory {
 public:
  /// An empty memory. @throws ConfigError when config is out of range.
  explicit CollisionFeatureMemory(const CollisionMemoryConfig& config = CollisionMemoryConfig());

  /// Adds the feature unless it duplicates an entry (see CollisionMemoryConfig); drops the oldest entry when the
  /// memory would exceed max_entries. O(size() * 128).
  /// @return true when added, false when a duplicate (nothing changed).
  /// @throws std::invalid_argument when the feature holds a non-finite value (nothing changed).
  bool add(const CollisionFeature& feature);

  /// Entries held.
  std::size_t size() const { return entries_.size(); }
  /// No entries.
  bool empty() const { return entries_.empty(); }
  /// @throws std::out_of_range when i >= size().
  const CollisionFeature& entry(std::size_t i) const;
  /// All entries, oldest first (index i is entry(i)).
  const std::deque<CollisionFeature>& entries() const { return entries_; }
  /// Changes whenever the content may have changed (add, clear, load); unique across all memories of the
  /// process, so a cache keyed on it (MemoryIndex) is never stale, even after an assignment.
  std::uint64_t revision() const { return revision_; }
  /// Entries dropped by the cap since construction (or load).
  std::size_t droppedByCap() const { return dropped_by_cap_; }
  /// The validated configuration.
  const CollisionMemoryConfig& config() const { return config_; }
  /// Removes every entry (the revision changes).
  void clear();

  /// Writes the file (format above) atomically (writeFileAtomically: a temporary renamed over path), making its
  /// folder first when it is missing. @throws std::runtime_error naming path when it cannot be written.
  void save(const std::string& path) const;

  /// Reads a file written by save(), entries verbatim (no de-duplication). Opens it read-only, never writes it.
  /// @throws CollisionMemoryFileError naming path and the problem when the file is missing or unreadable, empty,
  ///         not this format, of another version or descriptor size, truncated, has a count other than its entry
  ///         lines, a malformed line, a non-finite value, trailing bytes after the checksum, or a checksum
  ///         mismatch (checks in that order: a structural edit is reported as what it broke, any other edit as a
  ///         checksum mismatch); also when it holds more than config.max_entries entries.
  ///         ConfigError when config is out of range.
  static CollisionFeatureMemory load(const std::string& path,
                                     const CollisionMemoryConfig& config = CollisionMemoryConfig());

 private:
  bool isDuplicate(const CollisionFeature& feature) const;
  void touch();

  CollisionMemoryConfig config_;
  std::deque<CollisionFeature> entries_;
  std::uint64_t revision_ = 0;
  std::size_t dropped_by_cap_ = 0;
};

}  // namespace collision
}  // namespace visual_collision_learning

#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "visual_collision_learning/collision/collision_feature_memory.h"
#include "visual_collision_learning/vision/feature_set.h"

namespace visual_collision_learning {
namespace collision {

/// A frame keypoint whose descriptor matched a memory entry.
struct MemoryMatch {
  int feature = -1;       ///< index into the frame
  int memory = -1;        ///< index into the memory (CollisionFeatureMemory::entry)
  float distance = 0.0f;  ///< Euclidean descriptor distance to that entry (descriptor units)
  /// Distance to the second nearest entry; +inf when no other entry lies within match_distance / ratio (then it
  /// cannot fail the ratio test).
  float second_distance = std::numeric_limits<float>::infinity();
};

/// The two nearest memory entries of one descriptor, among those closer than a radius.
struct MemoryNeighbours {
  int first = -1, second = -1;  ///< memory indices; -1 when fewer entries lie within the radius
  float d1 = std::numeric_limits<float>::infinity(), d2 = std::numeric_limits<float>::infinity();  ///< distances
};

/// Exact nearest-neighbour search of SIFT descriptors in a CollisionFeatureMemory, the matching step of both
/// recognisers: a frame keypoint matches its nearest entry when d1 < match_distance and (Lowe's ratio test)
/// d1 < ratio * d2. Only entries within R = match_distance / ratio can change that verdict, so the search is a
/// range search of radius R, and it prunes with a lower bound that is cheap to compute:
/// \f[ \| {\bf U}({\bf a} - {\bf b}) \|^2 \le \| {\bf a} - {\bf b} \|^2 \f]
/// for the K = 32 orthonormal principal axes U of the memory's descriptors (Gram-Schmidt on cv::PCA's, so that the
/// bound holds exactly even for a rank-deficient memory). Stage 1 computes the bound over the first 16 axes for
/// every entry (SIMD over contiguous per-axis arrays); the survivors (about 3 % for SIFT) get the bound over all 32
/// axes; only the last survivors (about 0.1 %) get the full 128-D distance. A safety margin keeps float rounding
/// from ruling out a true neighbour. The result is the one a brute-force 2-NN search (cv::BFMatcher knnMatch,
/// NORM_L2) followed by the same tests gives (the tests check it on SIFT descriptors), about 5x faster: on one core
/// of the (shared, virtual) development machine, 2500 keypoints against 2000 entries took 15 ms of CPU (25-40 ms
/// under load), against 500 entries 4 ms; building the index over 2000 entries 20-50 ms (once per memory change).
/// Small memories (< 64 entries) are scanned without the bound.
///
/// Build: O(M * 128 * K) plus cv::PCA. Query: O(K * 128 + 16 M + survivors * (K + 128)) per keypoint.
/// Immutable once built: const members are thread-safe.
class MemoryIndex {
 public:
  /// An index of nothing: isCurrent() of every memory is false, match() finds nothing.
  MemoryIndex() = default;
  /// Copies the memory's descriptors and computes the axes.
  explicit MemoryIndex(const CollisionFeatureMemory& memory);

  /// True when the index was built from this memory as it is now (same revision).
  bool isCurrent(const CollisionFeatureMemory& memory) const { return built_ && revision_ == memory.revision(); }
  /// Entries indexed.
  std::size_t size() const { return count_; }

  /// The two nearest entries at distance < radius from descriptor (kDescriptorSize floats). No bound checks.
  MemoryNeighbours nearestTwo(const float* descriptor, double radius) const;

  /// The matches of every keypoint of frame (see the class comment), in keypoint order.
  /// @param match_distance > 0 (descriptor units); ratio in (0, 1]
  /// @throws std::invalid_argument when the frame is malformed or a parameter is out of range.
  std::vector<MemoryMatch> match(const vision::FeatureSet& frame, double match_distance, double ratio) const;
  /// The same for the keypoints listed in indices only (in that order).
  /// @throws std::invalid_argument also when an index is outside the frame.
  std::vector<MemoryMatch> match(const vision::FeatureSet& frame, const std::vector<int>& indices,
                                 double match_distance, double ratio) const;

 private:
  static constexpr int kAxes = 32;        ///< a multiple of 8
  static constexpr int kFirstStage = 16;  ///< axes of the bound computed for every entry
  static constexpr std::size_t kMinPruned = 64;

  /// Buffers of search(), reused across the keypoints of a frame.
  struct Scratch {
    std::vector<float> bound;
    std::vector<std::uint32_t> survivors;
  };
  /// nearestTwo() with the caller's buffers.
  MemoryNeighbours search(const float* descriptor, double radius, Scratch& scratch) const;

  bool built_ = false;
  std::uint64_t revision_ = 0;
  std::size_t count_ = 0;
  std::vector<float> data_;       ///< count_ x 128, row-major
  bool pruned_ = false;           ///< axes computed (count_ >= kMinPruned)
  std::vector<float> mean_;       ///< 128
  std::vector<float> axes_;       ///< kAxes x 128, orthonormal rows
  std::vector<float> projected_;  ///< count_ x kAxes: U (d_j - mean)
  std::size_t stride_ = 0;        ///< count_ rounded up to a multiple of 8
  std::vector<float> by_axis_;    ///< kFirstStage x stride_: the first axes of projected_, one array per axis
};

}  // namespace collision
}  // namespace visual_collision_learning

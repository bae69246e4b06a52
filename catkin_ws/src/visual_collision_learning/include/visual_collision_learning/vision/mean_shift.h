#pragma once

#include "visual_collision_learning/vision/motion_point.h"

#include <vector>

namespace visual_collision_learning {
namespace vision {

/// Kernel profile of the mean shift.
enum class MeanShiftKernel {
  /// Weight 1 inside the unit ball of the scaled space, 0 outside (the shadow of the Epanechnikov kernel,
  /// Comaniciu & Meer's choice). Converges in a few steps (~8 per point on 1900 SIFT matches).
  kFlat,
  /// Weight exp(-|d|^2 / 2), cut off at MeanShiftParams::gaussian_support. Smoother modes, but it crawls
  /// over flat density (~60 steps per point) and its support holds far more points: ~25x slower than kFlat.
  kGaussian
};

/// Mean shift parameters. The displacement and the position parts have their own bandwidths: a point
/// [v; p] is scaled to [v / h_v; p / h_p] and the mean shift runs there with unit bandwidth.
struct MeanShiftParams {
  MeanShiftKernel kernel = MeanShiftKernel::kFlat;
  double displacement_bandwidth_px = 1.5;  ///< h_v [pixels], > 0; well below the smallest motion to detect
  double position_bandwidth_px = 50.0;     ///< h_p [pixels], > 0
  double gaussian_support = 3.0;           ///< Gaussian cut-off radius in bandwidths, in [1, 10]
  int max_iterations = 100;                ///< per point, in [1, 100000]
  double convergence_tolerance = 1e-3;     ///< stop when a shift is shorter [bandwidths], in (0, 1)
  double merge_distance = 0.5;             ///< modes closer than this are one cluster [bandwidths], in (0, 10]
  /// Acceleration: a climb that comes closer than this to the end of an earlier converged climb stops
  /// there [bandwidths], in [0, merge_distance); 0 (the default) disables it. Worth ~1.5x for kGaussian
  /// (e.g. 0.05), nothing for kFlat; it can merge clusters that stalled on a plateau.
  double early_stop_distance = 0.0;

  /// Throws ConfigError naming the first field out of range ("mean_shift.<field>").
  void validate() const;
};

/// Clusters found by MeanShift::cluster.
struct MeanShiftResult {
  /// Mode of each cluster (the mean of its points' converged positions), unscaled [pixels].
  std::vector<MotionPoint> modes;
  std::vector<int> labels;         ///< cluster of each input point, an index into modes
  std::vector<int> cluster_sizes;  ///< points per cluster; clusters are ordered by size, largest first
  long long iterations = 0;        ///< mean shift steps taken over all points (diagnostics)
};

/// Mean shift clustering in R^4 (Comaniciu & Meer 2002), written out by hand.
///
/// Every point climbs the kernel density estimate,
/// \f[ {\bf y} \leftarrow \frac{\sum_i g(\|{\bf y} - {\bf x}_i\|^2)\,{\bf x}_i}{\sum_i g(\|{\bf y} - {\bf x}_i\|^2)}
/// \f] in the scaled space, until the shift is below convergence_tolerance. Neighbours are looked up in a hash grid
/// with cells as wide as the kernel support (3^4 cells per query), so one iteration costs the local density, not n; a
/// climb that reaches an earlier climb's end stops there (early_stop_distance). Converged modes closer than
/// merge_distance are merged greedily in point order (each compared with the first mode of a cluster). Deterministic:
/// same input, same output, bit for bit.
class MeanShift {
 public:
  /// @throws ConfigError when params are out of range.
  explicit MeanShift(const MeanShiftParams& params = MeanShiftParams());

  /// @throws std::invalid_argument when a coordinate is not finite. Empty input gives an empty result.
  MeanShiftResult cluster(const std::vector<MotionPoint>& points) const;

  const MeanShiftParams& params() const { return params_; }

 private:
  MeanShiftParams params_;
};

}  // namespace vision
}  // namespace visual_collision_learning

#include "visual_collision_learning/vision/body_selection.h"

#include <cmath>
#include <sstream>

namespace visual_collision_learning {
namespace vision {

BodySelection selectBodyCluster(const std::vector<MotionPoint>& points, const MeanShiftResult& clusters,
                                int min_cluster_size, double min_motion_px) {
  BodySelection selection;
  const std::size_t m = clusters.modes.size();
  if (points.empty()) {
    selection.reason = "no matched features to cluster";
    return selection;
  }
  if (clusters.labels.size() != points.size()) {
    std::ostringstream s;
    s << "cluster labels (" << clusters.labels.size() << ") do not match the points (" << points.size() << ")";
    selection.reason = s.str();
    return selection;
  }
  std::vector<double> norm_sum(m, 0.0);
  std::vector<int> count(m, 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const int c = clusters.labels[i];
    if (c < 0 || static_cast<std::size_t>(c) >= m) {
      selection.reason = "a cluster label is out of range";
      return selection;
    }
    norm_sum[c] += std::hypot(points[i].displacement.x, points[i].displacement.y);
    ++count[c];
  }
  int best = -1;
  double best_mean = -1.0;
  int largest = 0;
  for (std::size_t c = 0; c < m; ++c) {
    largest = std::max(largest, count[c]);
    if (count[c] < min_cluster_size) continue;
    const double mean = norm_sum[c] / count[c];
    if (mean > best_mean) {
      best_mean = mean;
      best = static_cast<int>(c);
    }
  }
  std::ostringstream s;
  if (best < 0) {
    s << "no cluster has min_cluster_size = " << min_cluster_size << " members (" << m << " clusters of "
      << points.size() << " matches, the largest has " << largest << ")";
    selection.reason = s.str();
    return selection;
  }
  selection.mean_displacement_norm_px = best_mean;
  if (!(best_mean > min_motion_px)) {
    s << "nothing moved: the largest mean displacement of a cluster is " << best_mean
      << " px, not above min_motion_px = " << min_motion_px << " px";
    selection.reason = s.str();
    return selection;
  }
  selection.found = true;
  selection.cluster = best;
  return selection;
}

}  // namespace vision
}  // namespace visual_collision_learning

#pragma once

#include "visual_collision_learning/vision/mean_shift.h"
#include "visual_collision_learning/vision/motion_point.h"

#include <string>
#include <vector>

namespace visual_collision_learning {
namespace vision {

/// The cluster chosen as the body by selectBodyCluster.
struct BodySelection {
  bool found = false;
  std::string reason;                    ///< why nothing was chosen (empty when found)
  int cluster = -1;                      ///< index into MeanShiftResult::modes, -1 when not found
  double mean_displacement_norm_px = 0;  ///< (1/|C|) sum |v_i| of the chosen (or best rejected) cluster [pixels]
};

/// Eq. 2: among clusters with at least min_cluster_size members, the one of largest mean |v_i|,
/// \f[ j^* = \arg\max_j \frac{1}{|C_j|} \sum_{i \in C_j} \|{\bf v}_i\| \f]
/// (ties go to the lower cluster index). Not found when no cluster is large enough, or when the best
/// mean |v| is below min_motion_px (nothing moved).
/// @param points the clustered points; clusters.labels must have one label per point
/// @param min_cluster_size >= 1
/// @param min_motion_px [pixels], >= 0
BodySelection selectBodyCluster(const std::vector<MotionPoint>& points, const MeanShiftResult& clusters,
                                int min_cluster_size, double min_motion_px);

}  // namespace vision
}  // namespace visual_collision_learning

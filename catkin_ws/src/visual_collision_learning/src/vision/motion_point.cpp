#include "visual_collision_learning/vision/motion_point.h"

namespace visual_collision_learning {
namespace vision {

std::vector<MotionPoint> motionPoints(const FeatureSet& before, const FeatureSet& after,
                                      const std::vector<Match>& matches) {
  std::vector<MotionPoint> points;
  points.reserve(matches.size());
  for (const Match& m : matches) {
    const Keypoint& b = before.keypoints.at(static_cast<std::size_t>(m.before));
    const Keypoint& a = after.keypoints.at(static_cast<std::size_t>(m.after));
    MotionPoint p;
    p.position = cv::Point2d(a.x, a.y);
    p.displacement = cv::Point2d(static_cast<double>(a.x) - b.x, static_cast<double>(a.y) - b.y);
    points.push_back(p);
  }
  return points;
}

}  // namespace vision
}  // namespace visual_collision_learning

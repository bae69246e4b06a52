#include "visual_collision_learning/evaluation/body_evaluation.h"

#include <algorithm>
#include <cmath>

namespace visual_collision_learning {
namespace evaluation {
namespace {

bool isArm(std::uint8_t label) { return label == 1 || label == 2; }

}  // namespace

BodyVerdict judgeBody(const cv::Mat& labels, bool found, const cv::Point2d& position, double near_px) {
  BodyVerdict v;
  v.found = found;
  if (!found || labels.empty() || !std::isfinite(position.x) || !std::isfinite(position.y)) return v;
  const int u = static_cast<int>(std::lround(position.x)), r = static_cast<int>(std::lround(position.y));
  const int reach = static_cast<int>(std::ceil(near_px));
  double best = -1;
  for (int y = std::max(0, r - reach); y <= std::min(labels.rows - 1, r + reach); ++y) {
    const std::uint8_t* row = labels.ptr<std::uint8_t>(y);
    for (int x = std::max(0, u - reach); x <= std::min(labels.cols - 1, u + reach); ++x) {
      if (!isArm(row[x])) continue;
      const double d = std::hypot(x - position.x, y - position.y);
      if (best < 0 || d < best) best = d;
    }
  }
  v.on_link = u >= 0 && r >= 0 && u < labels.cols && r < labels.rows && isArm(labels.at<std::uint8_t>(r, u));
  v.distance_px = v.on_link ? 0.0 : best;
  v.near_link = v.on_link || (best >= 0 && best <= near_px);
  return v;
}

HandMatchCounts evaluateHandMatching(const HandMatchInput& in) {
  HandMatchCounts counts;
  std::vector<int> match_of(in.before_points.size(), -1);
  for (const auto& m : in.matches) {
    if (m.first >= 0 && m.first < static_cast<int>(match_of.size())) match_of[m.first] = m.second;
  }
  const EvalCamera& c = in.camera;
  const Eigen::Isometry3d optical_from_world = c.world_from_optical.inverse();
  for (std::size_t i = 0; i < in.before_points.size(); ++i) {
    const cv::Point2f p = in.before_points[i];
    const int u = static_cast<int>(std::lround(p.x)), r = static_cast<int>(std::lround(p.y));
    if (u < 0 || r < 0 || u >= in.before_labels.cols || r >= in.before_labels.rows) continue;
    if (in.before_labels.at<std::uint8_t>(r, u) != 2) continue;
    const float z = in.before_depth.at<float>(r, u);
    if (!std::isfinite(z) || z <= 0) continue;
    // The surface point under the keypoint, carried by link 2 to its after pose.
    const Eigen::Vector3d world = c.world_from_optical * Eigen::Vector3d((p.x - c.cx) / c.fx * z, (p.y - c.cy) / c.fy * z, z);
    const Eigen::Vector3d in_link = in.link2_before.inverse() * world;
    if (in_link.x() < 0.5 * in.link2_length) continue;  // proximal half: not the hand
    const Eigen::Vector3d moved = optical_from_world * (in.link2_after * in_link);
    if (moved.z() <= 0) continue;
    const cv::Point2d truth(c.fx * moved.x() / moved.z() + c.cx, c.fy * moved.y() / moved.z() + c.cy);
    if (truth.x < 0 || truth.y < 0 || truth.x > c.width - 1 || truth.y > c.height - 1) continue;
    ++counts.features;
    const bool repeatable = std::any_of(in.after_points.begin(), in.after_points.end(), [&](const cv::Point2f& a) {
      return std::hypot(a.x - truth.x, a.y - truth.y) <= in.tolerance_px;
    });
    counts.repeatable += repeatable;
    const int j = match_of[i];
    if (j < 0 || j >= static_cast<int>(in.after_points.size())) {
      ++counts.no_match;
    } else if (std::hypot(in.after_points[j].x - truth.x, in.after_points[j].y - truth.y) <= in.tolerance_px) {
      ++counts.success;
    } else {
      ++counts.wrong;
    }
  }
  return counts;
}

}  // namespace evaluation
}  // namespace visual_collision_learning

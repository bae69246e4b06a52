#include "visual_collision_learning/evaluation/body_evaluation.h"

#include "visual_collision_learning/evaluation/surface_point.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace visual_collision_learning {
namespace evaluation {
namespace {

bool isArm(std::uint8_t label) { return label == 1 || label == 2; }

sim::PinholeCamera pinhole(const EvalCamera& c) {
  sim::PinholeCamera p;
  p.width = c.width;
  p.height = c.height;
  p.fx = c.fx;
  p.fy = c.fy;
  p.cx = c.cx;
  p.cy = c.cy;
  p.world_from_optical = c.world_from_optical;
  return p;
}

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
  return evaluateHandMatching(in, {in.tolerance_px}).front();
}

std::vector<HandMatchCounts> evaluateHandMatching(const HandMatchInput& in, const std::vector<double>& tolerances_px) {
  std::vector<HandMatchCounts> counts(tolerances_px.size());
  std::vector<int> match_of(in.before_points.size(), -1);
  for (const auto& m : in.matches) {
    if (m.first >= 0 && m.first < static_cast<int>(match_of.size())) match_of[m.first] = m.second;
  }
  const EvalCamera& c = in.camera;
  const sim::PinholeCamera camera = pinhole(c);
  const Eigen::Isometry3d optical_from_world = c.world_from_optical.inverse();
  const Eigen::Isometry3d link2_from_world = in.link2_before.inverse();
  for (std::size_t i = 0; i < in.before_points.size(); ++i) {
    const cv::Point2f p = in.before_points[i];
    const auto surface = surfacePointUnder(camera, in.before_labels, in.before_depth, Eigen::Vector2d(p.x, p.y));
    if (!surface || surface->link != 2) continue;
    // The surface point under the keypoint, carried by link 2 to its after pose.
    const Eigen::Vector3d in_link = link2_from_world * surface->world;
    if (in_link.x() < 0.5 * in.link2_length) continue;  // proximal half: not the hand
    const Eigen::Vector3d moved = optical_from_world * (in.link2_after * in_link);
    if (moved.z() <= 0) continue;
    const cv::Point2d truth(c.fx * moved.x() / moved.z() + c.cx, c.fy * moved.y() / moved.z() + c.cy);
    if (truth.x < 0 || truth.y < 0 || truth.x > c.width - 1 || truth.y > c.height - 1) continue;
    double nearest = std::numeric_limits<double>::infinity();  // of any after keypoint: did SIFT re-detect it?
    for (const cv::Point2f& a : in.after_points) nearest = std::min(nearest, std::hypot(a.x - truth.x, a.y - truth.y));
    const int j = match_of[i];
    const bool matched = j >= 0 && j < static_cast<int>(in.after_points.size());
    const double miss = matched ? std::hypot(in.after_points[j].x - truth.x, in.after_points[j].y - truth.y) : 0.0;
    for (std::size_t k = 0; k < tolerances_px.size(); ++k) {
      HandMatchCounts& n = counts[k];
      ++n.features;
      n.repeatable += nearest <= tolerances_px[k];
      if (!matched) {
        ++n.no_match;
      } else if (miss <= tolerances_px[k]) {
        ++n.success;
      } else {
        ++n.wrong;
      }
    }
  }
  return counts;
}

}  // namespace evaluation
}  // namespace visual_collision_learning

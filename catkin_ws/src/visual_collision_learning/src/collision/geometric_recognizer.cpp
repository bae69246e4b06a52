#include "visual_collision_learning/collision/geometric_recognizer.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <opencv2/features2d.hpp>
#include <sstream>
#include <stdexcept>

namespace visual_collision_learning {
namespace collision {

void GeometricRecognizerConfig::validate() const {
  if (!(min_height_m > 0.0 && min_height_m <= 1.0)) {
    throw ConfigError("collision.geometric.min_height_m", mustBe("in (0, 1]", min_height_m));
  }
  if (!(match_distance > 0.0 && match_distance <= 1e4)) {
    throw ConfigError("collision.geometric.match_distance", mustBe("in (0, 1e4]", match_distance));
  }
  if (!(ratio > 0.0 && ratio <= 1.0)) throw ConfigError("collision.geometric.ratio", mustBe("in (0, 1]", ratio));
  if (ransac_iterations < 1 || ransac_iterations > 100000) {
    throw ConfigError("collision.geometric.ransac_iterations", mustBe("in [1, 100000]", ransac_iterations));
  }
  if (!(inlier_m > 0.0 && inlier_m <= 0.1)) {
    throw ConfigError("collision.geometric.inlier_m", mustBe("in (0, 0.1]", inlier_m));
  }
  if (min_inliers < 3 || min_inliers > 100000) {
    throw ConfigError("collision.geometric.min_inliers", mustBe("in [3, 100000]", min_inliers));
  }
  if (!(max_tilt_deg >= 0.0 && max_tilt_deg <= 180.0)) {
    throw ConfigError("collision.geometric.max_tilt_deg", mustBe("in [0, 180]", max_tilt_deg));
  }
  if (!(contact_distance_m > 0.0 && contact_distance_m <= 1.0)) {
    throw ConfigError("collision.geometric.contact_distance_m", mustBe("in (0, 1]", contact_distance_m));
  }
  if (body_depth_radius_px < 0 || body_depth_radius_px > 10) {
    throw ConfigError("collision.geometric.body_depth_radius_px", mustBe("in [0, 10]", body_depth_radius_px));
  }
}

GeometricRecognizer::GeometricRecognizer(std::shared_ptr<const ContactGeometry> geometry,
                                         const GeometricRecognizerConfig& config)
    : geometry_(std::move(geometry)), config_(config) {
  config_.validate();
  if (!geometry_) throw std::invalid_argument("GeometricRecognizer: the contact geometry is null");
}

std::string GeometricRecognizer::name() const { return "geometric"; }

Recognition GeometricRecognizer::recognize(const vision::FeatureSet& frame, const RecognitionContext& context) {
  const std::string bad = frame.validationError();
  if (!bad.empty()) throw std::invalid_argument("GeometricRecognizer::recognize: " + bad);
  if (context.body_known && !context.body_px.allFinite()) {
    throw std::invalid_argument("GeometricRecognizer::recognize: the body position is not finite");
  }
  Recognition r;
  r.recognizer = name();
  r.score = -std::numeric_limits<double>::infinity();
  const ContactGeometry& g = *geometry_;
  if (g.empty()) {
    r.reason = "no contact geometry learnt yet: nothing to recognise";
    return r;
  }
  if (!context.body_known) {
    r.reason = "the body position is unknown";
    return r;
  }
  if (!context.depth) {
    r.reason = "no depth image for this frame";
    return r;
  }
  const DepthImage& depth = *context.depth;
  const std::string bad_depth = depth.validationError();
  if (!bad_depth.empty()) {
    r.reason = bad_depth;
    return r;
  }
  const auto body = depth.pointAt(context.body_px.x(), context.body_px.y(), config_.body_depth_radius_px);
  if (!body) {
    r.reason = "no valid depth at the body point";
    return r;
  }

  // 1. Keypoints above the table, matched with the obstacle's features.
  std::vector<int> above;
  std::vector<Eigen::Vector3d> above_points;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const auto p = depth.pointAt(frame.keypoints[i].x, frame.keypoints[i].y);
    if (p && g.table.height(*p) >= config_.min_height_m) {
      above.push_back(static_cast<int>(i));
      above_points.push_back(*p);
    }
  }
  if (indexed_revision_ != g.revision || obstacle_descriptors_.rows != static_cast<int>(g.obstacle.size())) {
    obstacle_descriptors_.create(static_cast<int>(g.obstacle.size()), vision::kDescriptorSize, CV_32F);
    for (std::size_t j = 0; j < g.obstacle.size(); ++j) {
      std::copy(g.obstacle[j].descriptor.begin(), g.obstacle[j].descriptor.end(),
                obstacle_descriptors_.ptr<float>(static_cast<int>(j)));
    }
    indexed_revision_ = g.revision;
  }
  std::vector<Eigen::Vector3d> src, dst;
  std::vector<int> pair_feature, pair_obstacle;
  if (!above.empty()) {
    cv::Mat candidates(static_cast<int>(above.size()), vision::kDescriptorSize, CV_32F);
    for (std::size_t k = 0; k < above.size(); ++k) frame.descriptors.row(above[k]).copyTo(candidates.row(static_cast<int>(k)));
    std::vector<std::vector<cv::DMatch>> knn;
    cv::BFMatcher(cv::NORM_L2).knnMatch(obstacle_descriptors_, candidates, knn, 2);
    // One obstacle feature per keypoint: the nearest keeps it (a repeated texture matched twice is one point).
    std::vector<const cv::DMatch*> best(above.size(), nullptr);
    for (const auto& m : knn) {
      if (m.empty() || m[0].distance > config_.match_distance) continue;
      if (m.size() == 2 && !(m[0].distance < config_.ratio * m[1].distance)) continue;
      const cv::DMatch*& kept = best[static_cast<std::size_t>(m[0].trainIdx)];
      if (!kept || m[0].distance < kept->distance) kept = &m[0];
    }
    for (std::size_t k = 0; k < above.size(); ++k) {
      if (!best[k]) continue;
      src.push_back(g.obstacle[static_cast<std::size_t>(best[k]->queryIdx)].point);
      dst.push_back(above_points[k]);
      pair_feature.push_back(above[k]);
      pair_obstacle.push_back(best[k]->queryIdx);
    }
  }

  // 2. The obstacle's pose: standing on the table, it may turn about the table's normal, not tip over.
  const Eigen::Vector3d n = g.table.normal;
  const double min_cos = std::cos(config_.max_tilt_deg * M_PI / 180.0);
  const auto upright = [n, min_cos](const Eigen::Matrix3d& rotation) { return (rotation * n).dot(n) >= min_cos; };
  const auto fit = fitRigidRansac(src, dst, config_.ransac_iterations, config_.inlier_m, config_.min_inliers, 1u, upright);
  std::ostringstream why;
  why << above.size() << " keypoints above the table, " << src.size() << " match the obstacle's "
      << g.obstacle.size() << " features";
  if (!fit) {
    why << ", no upright pose agreed by " << config_.min_inliers << " of them (spread wider than a line)";
    r.reason = why.str();
    return r;
  }
  std::vector<std::pair<int, int>> inliers;  // (frame keypoint, obstacle feature)
  for (int k : fit->inliers) {
    inliers.emplace_back(pair_feature[static_cast<std::size_t>(k)], pair_obstacle[static_cast<std::size_t>(k)]);
  }
  std::sort(inliers.begin(), inliers.end());
  for (const auto& [feature, obstacle] : inliers) {
    r.feature_indices.push_back(feature);
    r.positions_px.emplace_back(frame.keypoints[static_cast<std::size_t>(feature)].x,
                                frame.keypoints[static_cast<std::size_t>(feature)].y);
    r.memory_indices.push_back(obstacle);
  }

  // 3. The body point in the obstacle's learnt frame, against the locus.
  const Eigen::Vector3d learnt = fit->rotation.transpose() * (*body - fit->translation);
  double nearest = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& l : g.locus) nearest = std::min(nearest, (learnt - l).norm());
  r.score = config_.contact_distance_m - nearest;
  r.collision = nearest <= config_.contact_distance_m;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // of the obstacle as learnt
  for (const ObstacleFeature& f : g.obstacle) centre += f.point;
  centre /= static_cast<double>(g.obstacle.size());
  const double moved = (fit->rotation * centre + fit->translation - centre).norm();
  why << std::fixed << std::setprecision(1) << ", " << fit->inliers.size() << " agree on its pose (moved " << moved * 100.0
      << " cm since learning); the body point is " << nearest * 1000.0 << " mm from the nearest of "
      << g.locus.size() << " contact postures (a collision within " << config_.contact_distance_m * 1000.0 << " mm)";
  r.reason = why.str();
  return r;
}

}  // namespace collision
}  // namespace visual_collision_learning

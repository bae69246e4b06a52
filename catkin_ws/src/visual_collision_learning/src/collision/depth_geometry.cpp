#include "visual_collision_learning/collision/depth_geometry.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace visual_collision_learning {
namespace collision {

namespace {

bool valid(float z) { return std::isfinite(z) && z > 0.0f; }

/// Least-squares plane through points (the smallest principal axis), normal towards the origin.
Plane planeThrough(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : points) scatter += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  Plane plane;
  plane.normal = eig.eigenvectors().col(0).normalized();
  plane.offset = -plane.normal.dot(mean);
  if (plane.offset < 0.0) {  // the camera (origin) on the positive side
    plane.normal = -plane.normal;
    plane.offset = -plane.offset;
  }
  return plane;
}

/// Uniform index in [0, n) from integer draws: the same on every machine (std::uniform_int_distribution is not).
int draw(std::mt19937& rng, int n) { return static_cast<int>(rng() % static_cast<std::uint32_t>(n)); }

RigidFit rigidLeastSquares(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                           const std::vector<int>& use) {
  Eigen::Matrix3Xd a(3, use.size()), b(3, use.size());
  for (std::size_t k = 0; k < use.size(); ++k) {
    a.col(static_cast<Eigen::Index>(k)) = src[static_cast<std::size_t>(use[k])];
    b.col(static_cast<Eigen::Index>(k)) = dst[static_cast<std::size_t>(use[k])];
  }
  const Eigen::Matrix4d t = Eigen::umeyama(a, b, false);
  RigidFit fit;
  fit.rotation = t.topLeftCorner<3, 3>();
  fit.translation = t.topRightCorner<3, 1>();
  return fit;
}

std::vector<int> inliersOf(const RigidFit& fit, const std::vector<Eigen::Vector3d>& src,
                           const std::vector<Eigen::Vector3d>& dst, double inlier_m) {
  std::vector<int> in;
  for (std::size_t i = 0; i < src.size(); ++i) {
    if ((fit.rotation * src[i] + fit.translation - dst[i]).norm() <= inlier_m) in.push_back(static_cast<int>(i));
  }
  return in;
}

}  // namespace

std::string DepthImage::validationError() const {
  if (width <= 0 || height <= 0) return "the depth image is empty";
  if (depth_m.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    return "the depth image holds " + std::to_string(depth_m.size()) + " values for " + std::to_string(width) + " x " +
           std::to_string(height) + " pixels";
  }
  if (!(std::isfinite(fx) && fx > 0.0 && std::isfinite(fy) && fy > 0.0)) {
    return "the focal lengths fx, fy must be finite and > 0 (a camera_info without K?)";
  }
  if (!(std::isfinite(cx) && std::isfinite(cy))) return "the principal point cx, cy is not finite";
  return "";
}

Eigen::Vector3d DepthImage::backProject(double u, double v, double z) const {
  return Eigen::Vector3d((u - cx) / fx * z, (v - cy) / fy * z, z);
}

std::optional<Eigen::Vector3d> DepthImage::pointAt(double u, double v, int radius_px) const {
  // Outside the image (and so never converted: a huge coordinate would not fit an int).
  if (!(u > -0.5 && v > -0.5 && u < width - 0.5 && v < height - 0.5)) return std::nullopt;
  // The nearest pixel, as SIFT's keypoints place pixel centres at integer coordinates.
  const int ui = static_cast<int>(std::lround(u)), vi = static_cast<int>(std::lround(v));
  if (ui < 0 || vi < 0 || ui >= width || vi >= height) return std::nullopt;
  if (radius_px <= 0) {  // every keypoint of a frame: no allocation
    const float z = depth_m[static_cast<std::size_t>(vi) * static_cast<std::size_t>(width) + static_cast<std::size_t>(ui)];
    return valid(z) ? std::optional<Eigen::Vector3d>(backProject(u, v, z)) : std::nullopt;
  }
  std::vector<float> zs;
  const int r = std::max(0, radius_px);
  for (int y = std::max(0, vi - r); y <= std::min(height - 1, vi + r); ++y) {
    for (int x = std::max(0, ui - r); x <= std::min(width - 1, ui + r); ++x) {
      const float z = depth_m[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)];
      if (valid(z)) zs.push_back(z);
    }
  }
  if (zs.empty()) return std::nullopt;
  std::nth_element(zs.begin(), zs.begin() + static_cast<std::ptrdiff_t>(zs.size() / 2), zs.end());
  return backProject(u, v, zs[zs.size() / 2]);
}

std::optional<Plane> fitTablePlane(const DepthImage& depth, int stride_px, double tolerance_m, std::uint32_t seed,
                                   double* inlier_fraction) {
  if (!depth.validationError().empty() || stride_px < 1 || !(tolerance_m > 0.0)) return std::nullopt;
  std::vector<Eigen::Vector3d> samples;
  for (int v = stride_px / 2; v < depth.height; v += stride_px) {
    for (int u = stride_px / 2; u < depth.width; u += stride_px) {
      const float z = depth.depth_m[static_cast<std::size_t>(v) * static_cast<std::size_t>(depth.width) +
                                    static_cast<std::size_t>(u)];
      if (valid(z)) samples.push_back(depth.backProject(u, v, z));
    }
  }
  if (samples.size() < 3) return std::nullopt;
  std::mt19937 rng(seed);
  const int n = static_cast<int>(samples.size());
  std::size_t best_count = 0;
  Plane best;
  for (int it = 0; it < 200; ++it) {
    const Eigen::Vector3d& a = samples[static_cast<std::size_t>(draw(rng, n))];
    const Eigen::Vector3d& b = samples[static_cast<std::size_t>(draw(rng, n))];
    const Eigen::Vector3d& c = samples[static_cast<std::size_t>(draw(rng, n))];
    const Eigen::Vector3d normal = (b - a).cross(c - a);
    if (normal.norm() < 1e-9) continue;
    Plane p;
    p.normal = normal.normalized();
    p.offset = -p.normal.dot(a);
    std::size_t count = 0;
    for (const auto& s : samples) count += std::abs(p.height(s)) <= tolerance_m;
    if (count > best_count) {
      best_count = count;
      best = p;
    }
  }
  if (2 * best_count < samples.size()) return std::nullopt;
  std::vector<Eigen::Vector3d> in;
  for (const auto& s : samples) {
    if (std::abs(best.height(s)) <= tolerance_m) in.push_back(s);
  }
  const Plane plane = planeThrough(in);
  if (inlier_fraction) {
    std::size_t count = 0;
    for (const auto& s : samples) count += std::abs(plane.height(s)) <= tolerance_m;
    *inlier_fraction = static_cast<double>(count) / static_cast<double>(samples.size());
  }
  return plane;
}

std::optional<RigidFit> fitRigidRansac(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                                       int iterations, double inlier_m, int min_inliers, std::uint32_t seed,
                                       const std::function<bool(const Eigen::Matrix3d&)>& accept) {
  if (src.size() != dst.size()) {
    throw std::invalid_argument("fitRigidRansac: " + std::to_string(src.size()) + " source and " +
                                std::to_string(dst.size()) + " destination points");
  }
  for (std::size_t i = 0; i < src.size(); ++i) {
    if (!src[i].allFinite() || !dst[i].allFinite()) {
      throw std::invalid_argument("fitRigidRansac: pair " + std::to_string(i) + " is not finite");
    }
  }
  const int n = static_cast<int>(src.size());
  const int need = std::max(3, min_inliers);
  if (n < need) return std::nullopt;
  std::mt19937 rng(seed);
  std::vector<int> best;
  for (int it = 0; it < iterations; ++it) {
    const int i = draw(rng, n), j = draw(rng, n), k = draw(rng, n);
    if (i == j || j == k || i == k) continue;
    // Nearly collinear samples leave the rotation about their line undetermined.
    if ((src[j] - src[i]).cross(src[k] - src[i]).norm() < 1e-8 || (dst[j] - dst[i]).cross(dst[k] - dst[i]).norm() < 1e-8) {
      continue;
    }
    const RigidFit fit = rigidLeastSquares(src, dst, {i, j, k});
    if (accept && !accept(fit.rotation)) continue;
    std::vector<int> in = inliersOf(fit, src, dst, inlier_m);
    if (in.size() > best.size()) best = std::move(in);
  }
  if (static_cast<int>(best.size()) < need) return std::nullopt;
  // Inliers along one line (an edge, a thin obstacle) fix no rotation about it: no pose.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i : best) mean += src[static_cast<std::size_t>(i)];
  mean /= static_cast<double>(best.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (int i : best) scatter += (src[static_cast<std::size_t>(i)] - mean) * (src[static_cast<std::size_t>(i)] - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> spread(scatter / static_cast<double>(best.size()));
  if (std::sqrt(std::max(0.0, spread.eigenvalues()[1])) < inlier_m) return std::nullopt;
  RigidFit fit = rigidLeastSquares(src, dst, best);
  if (accept && !accept(fit.rotation)) return std::nullopt;
  fit.inliers = inliersOf(fit, src, dst, inlier_m);
  if (static_cast<int>(fit.inliers.size()) < need) return std::nullopt;
  return fit;
}

}  // namespace collision
}  // namespace visual_collision_learning

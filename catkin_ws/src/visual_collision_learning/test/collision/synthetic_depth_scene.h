#pragma once

// A synthetic camera over a table for the geometric recogniser's tests: a pinhole looking straight down at a table
// 1 m away, depth images written point by point, and SIFT-like features with seeded random descriptors.

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <vector>

#include "visual_collision_learning/collision/depth_geometry.h"
#include "visual_collision_learning/vision/feature_set.h"

namespace visual_collision_learning {
namespace collision {
namespace testing {

constexpr int kWidth = 320, kHeight = 240;
constexpr double kF = 400.0, kCx = 160.0, kCy = 120.0, kTable = 1.0;

/// The table everywhere, at kTable metres.
inline DepthImage tableDepth() {
  DepthImage d;
  d.width = kWidth;
  d.height = kHeight;
  d.depth_m.assign(static_cast<std::size_t>(kWidth * kHeight), static_cast<float>(kTable));
  d.fx = d.fy = kF;
  d.cx = kCx;
  d.cy = kCy;
  return d;
}

inline Eigen::Vector2d project(const Eigen::Vector3d& p) { return {kF * p.x() / p.z() + kCx, kF * p.y() / p.z() + kCy}; }

/// Writes p's depth into the (2r+1)^2 pixels around its projection; returns the projection.
inline Eigen::Vector2d put(DepthImage& d, const Eigen::Vector3d& p, int r = 0) {
  const Eigen::Vector2d px = project(p);
  const int u = static_cast<int>(std::lround(px.x())), v = static_cast<int>(std::lround(px.y()));
  for (int y = v - r; y <= v + r; ++y) {
    for (int x = u - r; x <= u + r; ++x) {
      if (x >= 0 && y >= 0 && x < d.width && y < d.height) {
        d.depth_m[static_cast<std::size_t>(y * d.width + x)] = static_cast<float>(p.z());
      }
    }
  }
  return px;
}

/// A descriptor far from every other one drawn (random, norm about 512 as SIFT's).
inline std::vector<float> randomDescriptor(std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, 45.0f);
  std::vector<float> d(vision::kDescriptorSize);
  for (float& v : d) v = std::abs(n(rng));
  return d;
}

/// Appends a keypoint at px with descriptor d.
inline void addFeature(vision::FeatureSet& f, const Eigen::Vector2d& px, const std::vector<float>& d, float size = 6.0f) {
  vision::Keypoint k;
  k.x = static_cast<float>(px.x());
  k.y = static_cast<float>(px.y());
  k.size = size;
  f.keypoints.push_back(k);
  cv::Mat row(1, vision::kDescriptorSize, CV_32F);
  std::copy(d.begin(), d.end(), row.ptr<float>());
  f.descriptors.push_back(row);
}

}  // namespace testing
}  // namespace collision
}  // namespace visual_collision_learning

#pragma once

// Shared by the vision tests and benchmarks: a seeded texture drawn with OpenCV alone, so that vision
// fixtures do not depend on the simulator.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdint>

namespace visual_collision_learning {
namespace test_support {

/// Random smooth colour texture with blobs and bars: plenty of SIFT keypoints.
inline cv::Mat syntheticTexture(cv::Size size, std::uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat coarse(std::max(2, size.height / 10), std::max(2, size.width / 10), CV_8UC3);
  rng.fill(coarse, cv::RNG::UNIFORM, 0, 256);
  cv::Mat image;
  cv::resize(coarse, image, size, 0, 0, cv::INTER_CUBIC);
  const int marks = size.area() / 400;
  for (int k = 0; k < marks; ++k) {
    const cv::Point c(rng.uniform(0, size.width), rng.uniform(0, size.height));
    const cv::Scalar color(rng.uniform(0, 256), rng.uniform(0, 256), rng.uniform(0, 256));
    if (k % 2 == 0) {
      cv::circle(image, c, rng.uniform(2, 8), color, -1, cv::LINE_AA);
    } else {
      cv::rectangle(image, c, c + cv::Point(rng.uniform(3, 12), rng.uniform(3, 12)), color, -1);
    }
  }
  return image;
}

}  // namespace test_support
}  // namespace visual_collision_learning

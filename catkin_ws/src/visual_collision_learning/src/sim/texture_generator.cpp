#include "visual_collision_learning/sim/texture_generator.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <random>

namespace visual_collision_learning {
namespace sim {

cv::Mat generateTexture(int width, int height, std::uint32_t seed, double feature_scale_px,
                        const TexturePalette& palette) {
  // std::mt19937 is specified bit-exactly by the standard; distributions are not, so draw integers only.
  std::mt19937 rng(seed);
  auto uniform = [&rng](int lo, int hi) { return lo + static_cast<int>(rng() % static_cast<unsigned>(hi - lo + 1)); };
  auto channel = [&](int k, int spread) { return std::clamp(palette.base[k] + uniform(-spread, spread), 0, 255); };
  // Argument evaluation order is unspecified in C++: draw channels in statements, not in one call.
  auto color = [&]() {
    const int r = channel(0, palette.spread);
    const int g = channel(1, palette.spread);
    const int b = channel(2, palette.spread);
    return cv::Scalar(r, g, b);
  };

  cv::Mat tex(height, width, CV_8UC3);
  // Smooth base: a coarse random grid, upsampled.
  cv::Mat coarse(std::max(2, height / 64), std::max(2, width / 64), CV_8UC3);
  for (int r = 0; r < coarse.rows; ++r) {
    for (int c = 0; c < coarse.cols; ++c) {
      const int spread = palette.base_spread >= 0 ? palette.base_spread : palette.spread / 2;
      cv::Vec3b& px = coarse.at<cv::Vec3b>(r, c);
      for (int k = 0; k < 3; ++k) px[k] = static_cast<unsigned char>(channel(k, spread));
    }
  }
  cv::resize(coarse, tex, tex.size(), 0, 0, cv::INTER_CUBIC);

  const double s = std::max(2.0, feature_scale_px);
  const int marks = static_cast<int>(palette.density * width * height / (s * s * 4.0));
  for (int k = 0; k < marks; ++k) {
    const int cx = uniform(0, width - 1);
    const int cy = uniform(0, height - 1);
    const cv::Point c(cx, cy);
    const int size = std::max(1, static_cast<int>(s * uniform(30, 200) / 100.0));
    switch (uniform(0, 4)) {
      case 0:
        cv::circle(tex, c, size, color(), cv::FILLED, cv::LINE_AA);
        break;
      case 1:
        cv::circle(tex, c, size, color(), std::max(1, size / 3), cv::LINE_AA);
        break;
      case 2: {
        const int dx = uniform(-size, size);
        const int dy = uniform(-size, size);
        const cv::Point d(dx, dy);
        cv::rectangle(tex, c - d, c + cv::Point(size, size / 2 + 1), color(), cv::FILLED, cv::LINE_AA);
        break;
      }
      case 3: {
        const int dx = uniform(-2 * size, 2 * size);
        const int dy = uniform(-2 * size, 2 * size);
        const cv::Point d(dx, dy);
        cv::line(tex, c, c + d, color(), std::max(1, size / 2), cv::LINE_AA);
        break;
      }
      default: {
        std::vector<cv::Point> tri{c};
        for (int corner = 0; corner < 2; ++corner) {
          const int dx = uniform(-size, size) * 2;
          const int dy = uniform(-size, size) * 2;
          tri.push_back(c + cv::Point(dx, dy));
        }
        cv::fillConvexPoly(tex, tri, color(), cv::LINE_AA);
        break;
      }
    }
  }
  cv::GaussianBlur(tex, tex, cv::Size(3, 3), 0.6);
  return tex;
}

}  // namespace sim
}  // namespace visual_collision_learning

#pragma once

#include "visual_collision_learning/sim/pinhole_camera.h"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <vector>

namespace visual_collision_learning {
namespace sim {

/// One textured box to draw.
struct RenderBox {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< centre in world
  Eigen::Vector3d size = Eigen::Vector3d::Zero();          ///< [m]
  int texture = -1;           ///< handle from OffscreenRenderer::addTexture
  Eigen::Vector2d texture_extent{1.0, 1.0};  ///< metres covered by one texture tile, along its s and t
  std::uint8_t label = 0;     ///< written into the label image
};

/// Outputs of one view. Pre-allocate with the right size and type to render into caller memory.
struct RenderTarget {
  cv::Mat rgb;     ///< CV_8UC3, RGB order
  cv::Mat depth;   ///< CV_32FC1, metres along the optical axis; NaN where nothing was hit (optional)
  cv::Mat labels;  ///< CV_8UC1 (optional)
};

/// Offscreen OpenGL rendering through OSMesa: no display, no GPU.
///
/// An OSMesa context is current per thread: every public call makes the context current in the calling
/// thread and releases it before returning, so calls may come from any thread, but never from two at once.
class OffscreenRenderer {
 public:
  /// Throws std::runtime_error if OSMesa cannot create a context.
  OffscreenRenderer(int width, int height);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  /// Uploads an RGB (CV_8UC3) texture with mipmaps; returns its handle.
  int addTexture(const cv::Mat& rgb);

  /// Draws the boxes as seen by the camera. Empty depth/labels in the target are skipped.
  /// With `backdrop` (a render of static scenery by the same camera, with the same outputs), only the
  /// boxes are rasterised and every pixel they leave empty is taken from the backdrop: the same image as
  /// drawing everything, provided the backdrop lies behind the boxes, at a fraction of the fragments.
  void render(const std::vector<RenderBox>& boxes, const PinholeCamera& camera, RenderTarget& target,
              const RenderTarget* backdrop = nullptr);

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Context;
  int width_;
  int height_;
  std::unique_ptr<Context> context_;
};

}  // namespace sim
}  // namespace visual_collision_learning

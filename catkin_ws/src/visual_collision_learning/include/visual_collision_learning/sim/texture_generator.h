#pragma once

#include <opencv2/core.hpp>

#include <cstdint>


namespace visual_collision_learning {
namespace sim {

/// Colours a texture draws from: each mark is `base` plus a uniform offset in [-spread, spread] per channel.
/// Distinct palettes keep the arm, the obstacles and the background apart to a human eye, while every
/// surface still carries plenty of corners and blobs for SIFT.
struct TexturePalette {
  cv::Vec3b base;    ///< RGB
  int spread = 60;   ///< per-channel colour variation of the marks
  double density = 1.0;  ///< marks per (feature scale)^2 area, relative
  int base_spread = -1;  ///< colour variation of the smooth base under the marks; < 0: spread / 2
};

/// A rich, deterministic RGB texture (blobs, bars, rings and triangles on a smooth base) of the given size:
/// the same bytes for the same seed on every machine (integer draws from std::mt19937 and integer drawing).
/// `feature_scale_px` is the typical size of a mark in texels.
cv::Mat generateTexture(int width, int height, std::uint32_t seed, double feature_scale_px,
                        const TexturePalette& palette);

}  // namespace sim
}  // namespace visual_collision_learning

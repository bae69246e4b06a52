#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace visual_collision_learning {
namespace arm_interface {

/// A camera frame decoded from a sensor_msgs/CompressedImage. Debian 12 packages no compressed_image_transport
/// plugin, so a camera streamed as JPEG or PNG (a real arm's camera on another machine, usually) is decoded here.
struct DecodedImage {
  cv::Mat image;         ///< 8-bit, 1 or 3 channels
  std::string encoding;  ///< sensor_msgs encoding of `image`: mono8, rgb8 or bgr8
};

/// Decodes `data` as compressed_image_transport writes it. `format` is its "<encoding>; jpeg compressed <bgr8|mono8>"
/// (or png; the bytes' channel order is the one after "compressed", BGR when none is named), or the older bare
/// "jpeg" / "png". The result keeps the camera's own encoding when it is mono8, rgb8 or bgr8 (rgba8 / bgra8 lose
/// alpha); a one-channel stream is mono8 whatever its name, other colour ones bgr8.
/// @throws std::invalid_argument naming the problem: no data, a depth stream (compressedDepth), a codec other than
/// jpeg or png, bytes that do not decode, or a decoded image that is not 8-bit.
DecodedImage decodeCompressedImage(const std::string& format, const std::vector<std::uint8_t>& data);

}  // namespace arm_interface
}  // namespace visual_collision_learning

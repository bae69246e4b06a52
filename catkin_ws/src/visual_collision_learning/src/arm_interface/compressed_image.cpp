#include "visual_collision_learning/arm_interface/compressed_image.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace visual_collision_learning {
namespace arm_interface {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

}  // namespace

DecodedImage decodeCompressedImage(const std::string& format, const std::vector<std::uint8_t>& data) {
  const std::string f = lower(format);
  if (f.find("compresseddepth") != std::string::npos) {
    throw std::invalid_argument("format '" + format + "' is a depth stream (compressedDepth), not a camera image");
  }
  const bool jpeg = f.find("jpeg") != std::string::npos || f.find("jpg") != std::string::npos;
  const bool png = f.find("png") != std::string::npos;
  if (!jpeg && !png) throw std::invalid_argument("format '" + format + "' names neither jpeg nor png");
  if (data.empty()) throw std::invalid_argument("no data (format '" + format + "')");
  const auto semicolon = format.find(';');
  const std::string original = semicolon == std::string::npos ? "" : trimmed(format.substr(0, semicolon));

  const cv::Mat decoded = cv::imdecode(cv::Mat(1, static_cast<int>(data.size()), CV_8UC1,
                                               const_cast<std::uint8_t*>(data.data())),
                                       cv::IMREAD_UNCHANGED);
  if (decoded.empty()) {
    throw std::invalid_argument(std::to_string(data.size()) + " bytes that do not decode as " + (jpeg ? "jpeg" : "png"));
  }
  if (decoded.depth() != CV_8U) {
    throw std::invalid_argument("a decoded image of " + std::to_string(8 * decoded.elemSize1()) +
                                "-bit channels: not an 8-bit camera image");
  }
  DecodedImage out;
  const int channels = decoded.channels();
  if (channels != 1 && channels != 3 && channels != 4) {
    throw std::invalid_argument("a decoded image of " + std::to_string(channels) + " channels");
  }
  // The bytes' channel order is what the format says was compressed ("... compressed rgb8" or "bgr8");
  // compressed_image_transport writes bgr8, and a bare "jpeg" / "png" is OpenCV's BGR.
  const std::string compressed_as =
      f.find("compressed") == std::string::npos ? "" : trimmed(f.substr(f.find("compressed") + 10));
  const bool data_rgb = compressed_as.rfind("rgb", 0) == 0;
  if (original == "mono8" || channels == 1) {  // a one-channel stream stays grey, whatever it was called
    out.encoding = "mono8";
    if (channels == 1) out.image = decoded;
    else if (channels == 4) cv::cvtColor(decoded, out.image, data_rgb ? cv::COLOR_RGBA2GRAY : cv::COLOR_BGRA2GRAY);
    else cv::cvtColor(decoded, out.image, data_rgb ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY);
    return out;
  }
  // The camera's own order back: rgb8 (and rgba8) cameras get rgb8, everything else bgr8.
  const bool rgb = original == "rgb8" || original == "rgba8";
  out.encoding = rgb ? "rgb8" : "bgr8";
  if (channels == 4) {
    cv::cvtColor(decoded, out.image, rgb == data_rgb ? cv::COLOR_BGRA2BGR : cv::COLOR_BGRA2RGB);
  } else if (rgb != data_rgb) {
    cv::cvtColor(decoded, out.image, cv::COLOR_BGR2RGB);  // a swap of channels 0 and 2, either way
  } else {
    out.image = decoded;
  }
  return out;
}

}  // namespace arm_interface
}  // namespace visual_collision_learning

#include "visual_collision_learning/arm_interface/compressed_image.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace ai = visual_collision_learning::arm_interface;

namespace {

/// A frame whose three channels differ (so that a swap of R and B shows): a red left half, a blue right half.
cv::Mat rgbFrame() {
  cv::Mat rgb(24, 32, CV_8UC3, cv::Scalar(0, 0, 0));
  rgb(cv::Rect(0, 0, 16, 24)).setTo(cv::Scalar(200, 20, 10));   // R, G, B
  rgb(cv::Rect(16, 0, 16, 24)).setTo(cv::Scalar(10, 40, 220));
  return rgb;
}

/// What compressed_image_transport sends: the image converted to bgr8 (or mono8), then encoded.
std::vector<std::uint8_t> encodedAsTheTransportDoes(const cv::Mat& rgb, const std::string& ext) {
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<std::uint8_t> bytes;
  EXPECT_TRUE(cv::imencode(ext, bgr, bytes));
  return bytes;
}

std::string problemOf(const std::string& format, const std::vector<std::uint8_t>& data) {
  try {
    ai::decodeCompressedImage(format, data);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(CompressedImage, PngOfAnRgbCameraComesBackIdenticalAndRgb) {
  const cv::Mat rgb = rgbFrame();
  const ai::DecodedImage d = ai::decodeCompressedImage("rgb8; png compressed bgr8", encodedAsTheTransportDoes(rgb, ".png"));
  EXPECT_EQ(d.encoding, "rgb8");
  ASSERT_EQ(d.image.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(d.image, rgb, cv::NORM_INF), 0.0);
}

TEST(CompressedImage, JpegKeepsTheChannelOrderWithinTheCodecsLoss) {
  const cv::Mat rgb = rgbFrame();
  const ai::DecodedImage d = ai::decodeCompressedImage("rgb8; jpeg compressed bgr8", encodedAsTheTransportDoes(rgb, ".jpg"));
  EXPECT_EQ(d.encoding, "rgb8");
  const cv::Vec3b left = d.image.at<cv::Vec3b>(12, 4), right = d.image.at<cv::Vec3b>(12, 28);
  EXPECT_GT(left[0], 150);  // red stays in channel 0
  EXPECT_LT(left[2], 60);
  EXPECT_GT(right[2], 170);  // blue in channel 2
  EXPECT_LT(right[0], 60);
}

TEST(CompressedImage, BgrAndBareFormatsGiveBgr8) {
  const cv::Mat rgb = rgbFrame();
  const auto bytes = encodedAsTheTransportDoes(rgb, ".png");
  for (const std::string format : {"bgr8; png compressed bgr8", "png"}) {
    const ai::DecodedImage d = ai::decodeCompressedImage(format, bytes);
    EXPECT_EQ(d.encoding, "bgr8") << format;
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    EXPECT_EQ(cv::norm(d.image, bgr, cv::NORM_INF), 0.0) << format;
  }
}

TEST(CompressedImage, BytesCompressedAsRgbAreReadAsRgb) {
  // A publisher that encoded the rgb8 buffer as it was (the bytes in R, G, B order) and says so.
  const cv::Mat rgb = rgbFrame();
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(cv::imencode(".png", rgb, bytes));
  const ai::DecodedImage as_rgb = ai::decodeCompressedImage("rgb8; png compressed rgb8", bytes);
  EXPECT_EQ(as_rgb.encoding, "rgb8");
  EXPECT_EQ(cv::norm(as_rgb.image, rgb, cv::NORM_INF), 0.0);
  const ai::DecodedImage as_bgr = ai::decodeCompressedImage("bgr8; png compressed rgb8", bytes);
  EXPECT_EQ(as_bgr.encoding, "bgr8");
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  EXPECT_EQ(cv::norm(as_bgr.image, bgr, cv::NORM_INF), 0.0);
}

TEST(CompressedImage, OneChannelStreamsAreMonoWhateverTheirName) {
  cv::Mat grey(6, 8, CV_8UC1, cv::Scalar(77));
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(cv::imencode(".png", grey, bytes));
  const ai::DecodedImage d = ai::decodeCompressedImage("8UC1; png compressed mono8", bytes);
  EXPECT_EQ(d.encoding, "mono8");
  EXPECT_EQ(d.image.type(), CV_8UC1);
}

TEST(CompressedImage, MonoStaysMono) {
  cv::Mat grey(10, 12, CV_8UC1, cv::Scalar(90));
  grey(cv::Rect(0, 0, 6, 10)).setTo(cv::Scalar(30));
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(cv::imencode(".png", grey, bytes));
  const ai::DecodedImage d = ai::decodeCompressedImage("mono8; png compressed mono8", bytes);
  EXPECT_EQ(d.encoding, "mono8");
  ASSERT_EQ(d.image.type(), CV_8UC1);
  EXPECT_EQ(cv::norm(d.image, grey, cv::NORM_INF), 0.0);
}

TEST(CompressedImage, RefusesWhatIsNoCameraImageNamingTheProblem) {
  const auto bytes = encodedAsTheTransportDoes(rgbFrame(), ".png");
  EXPECT_NE(problemOf("16UC1; compressedDepth png", bytes).find("depth stream"), std::string::npos);
  EXPECT_NE(problemOf("rgb8; theora", bytes).find("names neither jpeg nor png"), std::string::npos);
  EXPECT_NE(problemOf("rgb8; jpeg compressed bgr8", {}).find("no data"), std::string::npos);
  std::vector<std::uint8_t> garbage(100, 7);
  EXPECT_NE(problemOf("rgb8; jpeg compressed bgr8", garbage).find("100 bytes that do not decode as jpeg"), std::string::npos);
  cv::Mat deep(4, 4, CV_16UC1, cv::Scalar(1000));
  std::vector<std::uint8_t> png16;
  ASSERT_TRUE(cv::imencode(".png", deep, png16));
  EXPECT_NE(problemOf("mono16; png compressed mono16", png16).find("16-bit channels"), std::string::npos);
}

}  // namespace

#include "visual_collision_learning/vision/sift_extractor.h"

#include "visual_collision_learning/vision/config_error.h"
#include "../support/synthetic_texture.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>
#include <string>

namespace vision = visual_collision_learning::vision;

namespace {

/// Random smooth texture with blobs: plenty of SIFT keypoints.
cv::Mat texture(cv::Size size, std::uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat coarse(size.height / 8, size.width / 8, CV_8UC3);
  rng.fill(coarse, cv::RNG::UNIFORM, 0, 256);
  cv::Mat image;
  cv::resize(coarse, image, size, 0, 0, cv::INTER_CUBIC);
  for (int k = 0; k < 150; ++k) {
    const cv::Point c(rng.uniform(0, size.width), rng.uniform(0, size.height));
    cv::circle(image, c, rng.uniform(2, 9), cv::Scalar(rng.uniform(0, 256), rng.uniform(0, 256), rng.uniform(0, 256)),
               -1);
  }
  return image;
}

std::string configErrorParameter(const vision::SiftParams& params) {
  try {
    params.validate();
  } catch (const vision::ConfigError& e) {
    return e.parameter();
  }
  return "";
}

}  // namespace

TEST(SiftExtractor, EmptyImageThrowsSayingItIsEmpty) {
  vision::SiftExtractor extractor;
  try {
    extractor.extract(cv::Mat());
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos) << e.what();
  }
}

TEST(SiftExtractor, UnsupportedTypeThrows) {
  vision::SiftExtractor extractor;
  EXPECT_THROW(extractor.extract(cv::Mat(40, 40, CV_32FC1, cv::Scalar(0.5))), std::invalid_argument);
  EXPECT_THROW(extractor.extract(cv::Mat(40, 40, CV_16UC3, cv::Scalar(5, 5, 5))), std::invalid_argument);
}

TEST(SiftExtractor, ParamsOutOfRangeNameTheParameter) {
  vision::SiftParams p;
  EXPECT_EQ(configErrorParameter(p), "");
  p = vision::SiftParams();
  p.nfeatures = -1;
  EXPECT_EQ(configErrorParameter(p), "sift.nfeatures");
  p = vision::SiftParams();
  p.n_octave_layers = 0;
  EXPECT_EQ(configErrorParameter(p), "sift.n_octave_layers");
  p = vision::SiftParams();
  p.contrast_threshold = 0.0;
  EXPECT_EQ(configErrorParameter(p), "sift.contrast_threshold");
  p = vision::SiftParams();
  p.edge_threshold = 1.0;
  EXPECT_EQ(configErrorParameter(p), "sift.edge_threshold");
  p = vision::SiftParams();
  p.sigma = 0.0;
  EXPECT_EQ(configErrorParameter(p), "sift.sigma");
  for (const double scale : {0.0, -0.5, 1.01, std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::infinity()}) {
    p = vision::SiftParams();
    p.image_scale = scale;
    EXPECT_EQ(configErrorParameter(p), "sift.image_scale") << scale;
  }
  p.image_scale = 1.0;
  EXPECT_EQ(configErrorParameter(p), "");
  p.image_scale = 0.25;
  EXPECT_EQ(configErrorParameter(p), "");
  p = vision::SiftParams();
  p.roi = cv::Rect(-1, 0, 10, 10);
  EXPECT_EQ(configErrorParameter(p), "sift.roi");
  EXPECT_THROW(vision::SiftExtractor{p}, vision::ConfigError) << "the constructor validates";
  p.roi = cv::Rect(0, 0, 10, 10);
  EXPECT_NO_THROW(vision::SiftExtractor{p});
}

TEST(SiftExtractor, DescriptorsAreOneFloatRowOf128PerKeypoint) {
  vision::SiftExtractor extractor;
  const vision::FeatureSet f = extractor.extract(texture(cv::Size(320, 240), 7));
  ASSERT_GT(f.size(), 50u);
  EXPECT_EQ(f.descriptors.rows, static_cast<int>(f.size()));
  EXPECT_EQ(f.descriptors.cols, vision::kDescriptorSize);
  EXPECT_EQ(f.descriptors.type(), CV_32F);
  EXPECT_EQ(f.validationError(), "");
  for (const vision::Keypoint& k : f.keypoints) {
    EXPECT_GE(k.x, 0.0f);
    EXPECT_LT(k.x, 320.0f);
    EXPECT_GE(k.y, 0.0f);
    EXPECT_LT(k.y, 240.0f);
    EXPECT_GT(k.size, 0.0f);
  }
}

TEST(SiftExtractor, BlankImageGivesNoKeypointsAndAZeroBy128Matrix) {
  vision::SiftExtractor extractor;
  const vision::FeatureSet f = extractor.extract(cv::Mat(100, 100, CV_8UC1, cv::Scalar(128)));
  EXPECT_TRUE(f.empty());
  EXPECT_EQ(f.descriptors.rows, 0);
  EXPECT_EQ(f.descriptors.cols, vision::kDescriptorSize);
  EXPECT_EQ(f.validationError(), "");
}

TEST(SiftExtractor, RgbRgbaAndMonoOfTheSameImageGiveTheSameFeatures) {
  const cv::Mat rgb = texture(cv::Size(200, 160), 11);
  cv::Mat mono, rgba;
  cv::cvtColor(rgb, mono, cv::COLOR_RGB2GRAY);
  cv::cvtColor(rgb, rgba, cv::COLOR_RGB2RGBA);
  vision::SiftExtractor extractor;
  const vision::FeatureSet a = extractor.extract(rgb);
  const vision::FeatureSet b = extractor.extract(mono);
  const vision::FeatureSet c = extractor.extract(rgba);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.keypoints[i].x, b.keypoints[i].x);
    EXPECT_EQ(a.keypoints[i].y, c.keypoints[i].y);
  }
  EXPECT_EQ(cv::norm(a.descriptors, b.descriptors, cv::NORM_INF), 0.0);
}

TEST(SiftExtractor, RoiKeypointsComeInFullImageCoordinates) {
  const cv::Mat image = texture(cv::Size(320, 240), 3);
  const cv::Rect roi(60, 40, 160, 120);
  vision::SiftParams params;
  params.roi = roi;
  vision::SiftExtractor with_roi(params);
  vision::SiftExtractor plain;
  const vision::FeatureSet inside = with_roi.extract(image);
  const vision::FeatureSet cropped = plain.extract(image(roi).clone());
  ASSERT_GT(inside.size(), 10u);
  ASSERT_EQ(inside.size(), cropped.size());
  for (std::size_t i = 0; i < inside.size(); ++i) {
    EXPECT_FLOAT_EQ(inside.keypoints[i].x, cropped.keypoints[i].x + 60.0f);
    EXPECT_FLOAT_EQ(inside.keypoints[i].y, cropped.keypoints[i].y + 40.0f);
    EXPECT_TRUE(cv::Rect2f(roi).contains(cv::Point2f(inside.keypoints[i].x, inside.keypoints[i].y)));
  }
}

TEST(SiftExtractor, RoiOutsideTheImageThrowsNamingTheRoi) {
  vision::SiftParams params;
  params.roi = cv::Rect(300, 200, 100, 100);
  vision::SiftExtractor extractor(params);
  try {
    extractor.extract(texture(cv::Size(320, 240), 1));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sift.roi"), std::string::npos) << e.what();
  }
}

namespace {

/// The offset from (x, y) to the nearest keypoint of `set` [px].
cv::Point2d toNearest(const vision::FeatureSet& set, float x, float y) {
  cv::Point2d best(std::numeric_limits<double>::infinity(), 0.0);
  for (const vision::Keypoint& k : set.keypoints) {
    const cv::Point2d d(double{k.x} - x, double{k.y} - y);
    if (cv::norm(d) < cv::norm(best)) best = d;
  }
  return best;
}

double nearest(const vision::FeatureSet& set, float x, float y) { return cv::norm(toNearest(set, x, y)); }

}  // namespace

TEST(SiftExtractor, HalfResolutionKeypointsLieWhereFullResolutionOnesAre) {
  using visual_collision_learning::test_support::syntheticTexture;
  const cv::Mat image = syntheticTexture(cv::Size(640, 480), 2024);
  vision::SiftExtractor full;
  vision::SiftParams half_params;
  half_params.image_scale = 0.5;
  vision::SiftExtractor half(half_params);
  const vision::FeatureSet f = full.extract(image);
  const vision::FeatureSet h = half.extract(image);
  ASSERT_GT(h.size(), 300u);
  EXPECT_LT(h.size(), f.size()) << "the smallest keypoints are gone";
  EXPECT_EQ(h.validationError(), "");
  std::size_t close = 0;
  cv::Point2d offset_sum(0.0, 0.0);
  double min_size = std::numeric_limits<double>::infinity();
  for (const vision::Keypoint& k : h.keypoints) {
    EXPECT_GE(k.x, 0.0f);
    EXPECT_LT(k.x, 640.0f);
    EXPECT_GE(k.y, 0.0f);
    EXPECT_LT(k.y, 480.0f);
    const cv::Point2d d = toNearest(f, k.x, k.y);
    if (cv::norm(d) <= 1.5) {
      ++close;
      offset_sum += d;
    }
    min_size = std::min(min_size, static_cast<double>(k.size));
  }
  EXPECT_GT(static_cast<double>(close), 0.8 * static_cast<double>(h.size()))
      << close << " of " << h.size() << " half-resolution keypoints within 1.5 px of a full-resolution one";
  // No systematic offset: mapping x / scale alone would leave (0.25, 0.25) px (OpenCV's SIFT positions are biased).
  const cv::Point2d mean_offset = offset_sum / static_cast<double>(close);
  EXPECT_NEAR(mean_offset.x, 0.0, 0.08);
  EXPECT_NEAR(mean_offset.y, 0.0, 0.08);
  // Sizes are full-resolution diameters: the smallest SIFT keypoint at half resolution is twice the full one's.
  double full_min_size = std::numeric_limits<double>::infinity();
  for (const vision::Keypoint& k : f.keypoints) full_min_size = std::min(full_min_size, static_cast<double>(k.size));
  EXPECT_NEAR(min_size / full_min_size, 2.0, 0.3);
}

TEST(SiftExtractor, HalfResolutionWithRoiIsTheCropAtHalfResolutionShifted) {
  using visual_collision_learning::test_support::syntheticTexture;
  const cv::Mat image = syntheticTexture(cv::Size(640, 480), 31);
  const cv::Rect roi(120, 90, 400, 300);
  vision::SiftParams params;
  params.image_scale = 0.5;
  vision::SiftExtractor plain(params);
  params.roi = roi;
  vision::SiftExtractor with_roi(params);
  const vision::FeatureSet inside = with_roi.extract(image);
  const vision::FeatureSet cropped = plain.extract(image(roi).clone());
  ASSERT_GT(inside.size(), 50u);
  ASSERT_EQ(inside.size(), cropped.size());
  for (std::size_t i = 0; i < inside.size(); ++i) {
    EXPECT_FLOAT_EQ(inside.keypoints[i].x, cropped.keypoints[i].x + 120.0f);
    EXPECT_FLOAT_EQ(inside.keypoints[i].y, cropped.keypoints[i].y + 90.0f);
    EXPECT_TRUE(cv::Rect2f(roi).contains(cv::Point2f(inside.keypoints[i].x, inside.keypoints[i].y)));
  }
  vision::SiftExtractor full_roi([&] {
    vision::SiftParams p;
    p.roi = roi;
    return p;
  }());
  const vision::FeatureSet f = full_roi.extract(image);
  std::size_t close = 0;
  for (const vision::Keypoint& k : inside.keypoints) close += nearest(f, k.x, k.y) <= 1.5 ? 1 : 0;
  EXPECT_GT(static_cast<double>(close), 0.8 * static_cast<double>(inside.size())) << close << " of " << inside.size();
}

TEST(SiftExtractor, OddSizedImageAtAScaleKeepsKeypointsInside) {
  using visual_collision_learning::test_support::syntheticTexture;
  const cv::Mat image = syntheticTexture(cv::Size(333, 251), 17);
  vision::SiftParams params;
  params.image_scale = 0.3;
  vision::SiftExtractor extractor(params);
  const vision::FeatureSet f = extractor.extract(image);
  ASSERT_GT(f.size(), 5u);
  for (const vision::Keypoint& k : f.keypoints) {
    EXPECT_TRUE(cv::Rect2f(0, 0, 333, 251).contains(cv::Point2f(k.x, k.y))) << k.x << ", " << k.y;
  }
  EXPECT_NO_THROW(extractor.extract(cv::Mat(1, 1, CV_8UC1, cv::Scalar(7)))) << "a 1 x 1 image stays 1 x 1";
}

TEST(FeatureSet, ConvertsToAndFromOpenCvKeypoints) {
  const std::vector<cv::KeyPoint> cv_keypoints{cv::KeyPoint(cv::Point2f(1.5f, 2.5f), 3.0f, 45.0f, 0.25f, 513)};
  const std::vector<vision::Keypoint> k = vision::fromCvKeypoints(cv_keypoints);
  ASSERT_EQ(k.size(), 1u);
  EXPECT_EQ(k[0].x, 1.5f);
  EXPECT_EQ(k[0].y, 2.5f);
  EXPECT_EQ(k[0].size, 3.0f);
  EXPECT_EQ(k[0].angle, 45.0f);
  EXPECT_EQ(k[0].response, 0.25f);
  EXPECT_EQ(k[0].octave, 513);
  const std::vector<cv::KeyPoint> back = vision::toCvKeypoints(k);
  EXPECT_EQ(back[0].pt, cv_keypoints[0].pt);
  EXPECT_EQ(back[0].octave, 513);
}

TEST(FeatureSet, ValidationNamesWhatIsWrong) {
  vision::FeatureSet f;
  EXPECT_EQ(f.validationError(), "");
  f.keypoints.resize(2);
  EXPECT_NE(f.validationError().find("empty"), std::string::npos);
  f.descriptors = cv::Mat::zeros(2, 64, CV_32F);
  EXPECT_NE(f.validationError().find("128"), std::string::npos);
  f.descriptors = cv::Mat::zeros(3, 128, CV_32F);
  EXPECT_NE(f.validationError().find("rows"), std::string::npos);
  f.descriptors = cv::Mat::zeros(2, 128, CV_8U);
  EXPECT_NE(f.validationError().find("CV_32F"), std::string::npos);
  f.descriptors = cv::Mat::zeros(2, 128, CV_32F);
  EXPECT_EQ(f.validationError(), "");
  f.keypoints[1].x = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(f.validationError().find("non-finite"), std::string::npos);
}

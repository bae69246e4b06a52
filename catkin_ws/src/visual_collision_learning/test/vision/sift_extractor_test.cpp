#include "visual_collision_learning/vision/sift_extractor.h"

#include "visual_collision_learning/vision/config_error.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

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
